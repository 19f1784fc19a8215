//! What `ashlight view` plays of a glTF file's animations: which one, where in it, paused or
//! not — advanced by the time between frames, looping, and moved by keys (space pauses,
//! `[` and `]` switch animation, the left and right arrows scrub a tenth of a second).

use ashlight::{AnimatedScene, RenderScene};
use std::sync::Arc;
use std::time::Duration;

/// Seconds one press of an arrow key moves the time.
const SCRUB_SECONDS: f32 = 0.1;

/// The animation playing in the viewer.
pub(crate) struct Player {
    source: Arc<AnimatedScene>,
    /// Index into the scene's animations.
    animation: usize,
    /// Seconds into it.
    pub(crate) time: f32,
    pub(crate) paused: bool,
}

impl Player {
    /// Plays the first animation of `source` from its start, or `None` when it has none.
    pub(crate) fn new(source: Arc<AnimatedScene>) -> Option<Self> {
        (!source.scene.animations.is_empty()).then_some(Self {
            source,
            animation: 0,
            time: 0.0,
            paused: false,
        })
    }

    /// The scene the viewer draws, carrying the animation (posed by `RenderOptions::time`).
    pub(crate) fn scene(&self) -> RenderScene {
        self.source.playing(Some(self.animation))
    }

    fn duration(&self) -> f32 {
        self.source.scene.animations[self.animation].duration()
    }

    /// Advances the time by `elapsed` unless paused, looping at the end.
    pub(crate) fn advance(&mut self, elapsed: Duration) {
        if !self.paused {
            self.time += elapsed.as_secs_f32();
        }
        self.wrap();
    }

    fn wrap(&mut self) {
        let d = self.duration();
        self.time = if d > 0.0 {
            self.time.rem_euclid(d)
        } else {
            0.0
        };
    }

    /// Handles a playback key (`" "`, `"["`, `"]"`, `"left"`, `"right"`); returns whether the
    /// animation changed (the viewer then takes [`Player::scene`] again).
    pub(crate) fn key(&mut self, key: &str) -> bool {
        let count = self.source.scene.animations.len();
        match key {
            " " => self.paused = !self.paused,
            "[" | "]" => {
                self.animation = if key == "]" {
                    (self.animation + 1) % count
                } else {
                    (self.animation + count - 1) % count
                };
                self.time = 0.0;
                return true;
            }
            "left" | "right" => {
                self.paused = true;
                self.time += if key == "right" {
                    SCRUB_SECONDS
                } else {
                    -SCRUB_SECONDS
                };
                self.wrap();
            }
            _ => {}
        }
        false
    }

    /// `"Walk" 0.35/0.71 s` (with `paused` when paused), for the window title.
    pub(crate) fn describe(&self) -> String {
        let a = &self.source.scene.animations[self.animation];
        format!(
            "{:?} {:.2}/{:.2} s{}",
            a.name.as_deref().unwrap_or(""),
            self.time,
            a.duration(),
            if self.paused { " paused" } else { "" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fox() -> Player {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/Fox/Fox.glb");
        let scene = AnimatedScene::load(&path, &Default::default()).unwrap();
        Player::new(Arc::new(scene)).unwrap()
    }

    #[test]
    fn keys_pause_switch_and_scrub_and_time_loops() {
        let mut p = fox();
        p.advance(Duration::from_millis(500));
        assert!((p.time - 0.5).abs() < 1e-6);
        p.key(" ");
        p.advance(Duration::from_secs(1));
        assert!((p.time - 0.5).abs() < 1e-6, "paused");
        p.key("right");
        assert!((p.time - 0.6).abs() < 1e-6);
        assert!(p.key("]"));
        assert!(
            p.describe().starts_with(r#""Walk" 0.00/0.71 s paused"#),
            "{}",
            p.describe()
        );
        p.key(" ");
        p.advance(Duration::from_secs(1));
        assert!(
            (p.time - (1.0 - 0.708_333)).abs() < 1e-3,
            "looped: {}",
            p.time
        );
        assert!(p.key("["));
        assert!(p.key("["));
        assert!(p.describe().starts_with(r#""Run""#), "{}", p.describe());
        p.key("left");
        assert!(
            p.time > 1.0,
            "scrubbing back from 0 wraps to the end: {}",
            p.time
        );
        assert!(p.scene().animation.is_some());
    }
}
