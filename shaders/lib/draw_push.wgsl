// The push constant of a pass that draws the scene's draws one by one: the draw's index into
// `draws` (frame.wgsl), pushed before each draw call.

struct DrawPush {
    draw: u32,
}

var<immediate> push: DrawPush;
