//! Renderers that share pipelines (`Renderer::sharing_pipelines`): what one has made the
//! other uses without making it again, also when both draw at the same time on two
//! threads, and the images are those of a renderer of its own (lavapipe, validation on).

use ashlight::{builtin, Readback, RenderOptions, RenderScene, Renderer};
use ashlight_device::{Context, ContextDesc};

fn options() -> RenderOptions {
    RenderOptions {
        width: 48,
        height: 48,
        ..Default::default()
    }
}

fn scene(name: &str) -> RenderScene {
    builtin::load(name).unwrap()
}

fn render(renderer: &mut Renderer, scene: &RenderScene) -> Vec<[u8; 4]> {
    let out = renderer.render(scene, &options(), Readback::Ldr8).unwrap();
    out.ldr8.unwrap()
}

#[test]
fn a_sharing_renderer_makes_no_pipeline_the_first_made() {
    let ctx = Context::new(ContextDesc::for_tests()).unwrap();
    let validation = ctx.validation();
    let mut first = Renderer::with_context(ctx).unwrap();
    let teapot = scene("teapot-gouraud");
    let image = render(&mut first, &teapot);
    let made = first.pipelines_made();
    assert!(made > 0);
    let mut second = first.sharing_pipelines().unwrap();
    assert_eq!(render(&mut second, &teapot), image);
    assert_eq!(
        second.pipelines_made(),
        made,
        "the second made pipelines again"
    );
    // A new scene's pipelines, made by the second, serve the first.
    let shadows = scene("shadows-map");
    let shadows_image = render(&mut second, &shadows);
    let more = second.pipelines_made();
    assert!(more > made);
    assert_eq!(render(&mut first, &shadows), shadows_image);
    assert_eq!(first.pipelines_made(), more);
    assert_eq!(validation.errors(), 0);
}

#[test]
fn sharing_renderers_drawing_at_once_make_each_pipeline_once() {
    let names = ["teapot-flat", "torus-textured", "spotlight-wall", "tori"];
    // What each scene looks like from a renderer of its own, and how many pipelines that
    // makes for all of them.
    let ctx = Context::new(ContextDesc::for_tests()).unwrap();
    let mut alone = Renderer::with_context(ctx.clone()).unwrap();
    let expected: Vec<Vec<[u8; 4]>> = names
        .iter()
        .map(|n| render(&mut alone, &scene(n)))
        .collect();
    let made_alone = alone.pipelines_made();
    drop(alone);

    let validation = ctx.validation();
    let mut first = Renderer::with_context(ctx).unwrap();
    let mut second = first.sharing_pipelines().unwrap();
    // Both renderers draw every scene, the second in the opposite order, at the same time.
    let (a, b) = std::thread::scope(|threads| {
        let a = threads.spawn(|| {
            let images: Vec<Vec<[u8; 4]>> = names
                .iter()
                .map(|n| render(&mut first, &scene(n)))
                .collect();
            images
        });
        let b = threads.spawn(|| {
            let mut images: Vec<Vec<[u8; 4]>> = names
                .iter()
                .rev()
                .map(|n| render(&mut second, &scene(n)))
                .collect();
            images.reverse();
            images
        });
        (a.join().unwrap(), b.join().unwrap())
    });
    assert_eq!(a, expected);
    assert_eq!(b, expected);
    assert_eq!(first.pipelines_made(), made_alone);
    assert_eq!(second.pipelines_made(), made_alone);
    assert_eq!(validation.errors(), 0);
}
