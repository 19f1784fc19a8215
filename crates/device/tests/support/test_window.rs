//! The winit side of the windowed tests, shared by ashlight-device's and ashlight's
//! `tests/window.rs` (each includes this file with `#[path]`; winit is a dev-dependency of
//! both): one window on the X display, its events pumped without blocking, the latest resize
//! reported once. winit allows one event loop per process, so those tests are plain `main`s
//! (`harness = false`).

use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::platform::pump_events::EventLoopExtPumpEvents;
use winit::platform::x11::EventLoopBuilderExtX11;
use winit::raw_window_handle::{
    HasDisplayHandle, HasWindowHandle, RawDisplayHandle, RawWindowHandle,
};
use winit::window::{Window, WindowId};

/// The window and what its events said.
struct App {
    title: String,
    size: PhysicalSize<u32>,
    window: Option<Window>,
    resized: Option<PhysicalSize<u32>>,
    error: Option<String>,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title(self.title.clone())
            .with_inner_size(self.size);
        match event_loop.create_window(attributes) {
            Ok(window) => self.window = Some(window),
            Err(e) => self.error = Some(format!("creating the window failed: {e}")),
        }
    }

    fn window_event(&mut self, _: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        if let WindowEvent::Resized(size) = event {
            self.resized = Some(size);
        }
    }
}

/// A test's window and its event loop.
pub struct TestWindow {
    event_loop: EventLoop<()>,
    app: App,
}

impl TestWindow {
    /// Opens a `width`×`height` window titled `title`. Panics — the test fails, it never
    /// skips — when `DISPLAY` is unset (the message says to run `how_to_run`), when there is
    /// no event loop on the display, or when no window appears within 10 s.
    pub fn open(title: &str, width: u32, height: u32, how_to_run: &str) -> Self {
        assert!(
            std::env::var_os("DISPLAY").is_some(),
            "the window test needs an X display and DISPLAY is not set: run it under \
             `{how_to_run}`"
        );
        let event_loop = EventLoop::builder()
            .with_any_thread(true)
            .build()
            .unwrap_or_else(|e| panic!("no winit event loop on DISPLAY: {e}"));
        let mut w = Self {
            event_loop,
            app: App {
                title: title.to_owned(),
                size: PhysicalSize::new(width, height),
                window: None,
                resized: None,
                error: None,
            },
        };
        let start = Instant::now();
        while w.app.window.is_none() && w.app.error.is_none() {
            assert!(
                start.elapsed() < Duration::from_secs(10),
                "no window after 10 s"
            );
            let _ = w
                .event_loop
                .pump_app_events(Some(Duration::from_millis(5)), &mut w.app);
        }
        if let Some(e) = &w.app.error {
            panic!("{e}");
        }
        w
    }

    fn window(&self) -> &Window {
        self.app.window.as_ref().expect("the window is open")
    }

    /// The raw display and window handles, for a Vulkan surface (which must be destroyed
    /// before [`TestWindow::close`]).
    pub fn handles(&self) -> (RawDisplayHandle, RawWindowHandle) {
        let w = self.window();
        (
            w.display_handle().expect("display handle").as_raw(),
            w.window_handle().expect("window handle").as_raw(),
        )
    }

    /// The size of the window's client area.
    pub fn inner_size(&self) -> (u32, u32) {
        let s = self.window().inner_size();
        (s.width, s.height)
    }

    /// Handles the events that arrived, without blocking; the window's new size if it was
    /// resized since the last call.
    pub fn pump(&mut self) -> Option<(u32, u32)> {
        let _ = self
            .event_loop
            .pump_app_events(Some(Duration::ZERO), &mut self.app);
        self.app.resized.take().map(|s| (s.width, s.height))
    }

    /// Asks the window manager for a new client-area size (it arrives as a resize event).
    pub fn request_size(&self, width: u32, height: u32) {
        let _ = self
            .window()
            .request_inner_size(PhysicalSize::new(width, height));
    }

    /// Resizes the window `plan.count` times, to `(plan.size)(i)` for i = 1..=count; after
    /// each request, calls `frame` until the swapchain has presented `plan.frames_each` more
    /// frames and has the new size. Panics when a resize takes longer than `plan.timeout`.
    pub fn resize_repeatedly(
        &mut self,
        swapchain: &mut ashlight_device::Swapchain,
        plan: Resizes<impl Fn(u32) -> (u32, u32)>,
        mut frame: impl FnMut(&mut Self, &mut ashlight_device::Swapchain),
    ) {
        let extent = |s: &ashlight_device::Swapchain| (s.extent().width, s.extent().height);
        let timeout = plan.timeout;
        for i in 1..=plan.count {
            let wanted = (plan.size)(i);
            self.request_size(wanted.0, wanted.1);
            let goal = swapchain.presented() + plan.frames_each;
            let start = Instant::now();
            while swapchain.presented() < goal || extent(swapchain) != wanted {
                assert!(
                    start.elapsed() < timeout,
                    "resize {i}: the swapchain is {:?} after {timeout:?}, expected {wanted:?}",
                    extent(swapchain)
                );
                frame(self, swapchain);
            }
        }
    }

    /// Closes the window and handles the resulting events.
    pub fn close(mut self) {
        self.app.window = None;
        let _ = self
            .event_loop
            .pump_app_events(Some(Duration::ZERO), &mut self.app);
    }
}

/// How [`TestWindow::resize_repeatedly`] resizes: `count` times, to `size(i)`, each time
/// until `frames_each` more frames were presented, within `timeout`.
pub struct Resizes<S> {
    pub count: u32,
    pub size: S,
    pub frames_each: u64,
    pub timeout: Duration,
}
