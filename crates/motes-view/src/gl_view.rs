//! Drawing the scene on the window's GPU path (OpenGL 3.3 through egui_glow): particles as
//! instanced camera-facing sprites with the scene's colours, sizes and blend mode (sorted back
//! to front when alpha-blended), props as shaded meshes, colliders, gizmos and velocity vectors
//! as lines, all against one depth buffer.

use eframe::glow::{self, HasContext};
use glam::{Mat4, Vec3};

/// What one frame of the viewport draws, prepared on the interface thread.
#[derive(Clone, Debug, Default)]
pub struct DrawList {
    /// Camera to clip space.
    pub projection: Mat4,
    /// World to camera.
    pub view: Mat4,
    /// Background, sRGB RGBA in [0, 1].
    pub background: [f32; 4],
    /// Per particle: x, y, z, diameter, then linear r, g, b, a.
    pub sprites: Vec<f32>,
    /// Additive light instead of alpha blending.
    pub additive: bool,
    /// Opaque discs: no blending, depth written (nearest wins).
    pub opaque: bool,
    /// Drawn diameter over the particle's.
    pub size_scale: f32,
    /// Smallest drawn radius, pixels.
    pub min_pixels: f32,
    /// Largest drawn radius, pixels (decides between point sprites and quads).
    pub max_pixels: f32,
    /// Line segments: x, y, z, r, g, b, a per vertex, two vertices each.
    pub lines: Vec<f32>,
    /// Shaded triangles: x, y, z, nx, ny, nz, r, g, b per vertex.
    pub triangles: Vec<f32>,
}

/// The GL objects, made once with the window's context.
pub struct GlView {
    sprite: glow::Program,
    flat: glow::Program,
    shaded: glow::Program,
    vao: glow::VertexArray,
    sprites: glow::Buffer,
    lines: glow::Buffer,
    triangles: glow::Buffer,
}

const SPRITE_VS: &str = r#"
layout(location = 0) in vec4 a_pos_size;
layout(location = 1) in vec4 a_color;
uniform mat4 u_view;
uniform mat4 u_proj;
uniform float u_scale;
uniform float u_min_px;
uniform vec2 u_viewport;
uniform float u_points;
out vec2 v_uv;
out vec4 v_color;
void main() {
    vec2 corners[4] = vec2[4](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
    vec4 vp = u_view * vec4(a_pos_size.xyz, 1.0);
    float r = 0.5 * a_pos_size.w * u_scale;
    float px = r * u_proj[1][1] * u_viewport.y * 0.5 / max(-vp.z, 1e-6);
    if (u_points > 0.5) {
        // One vertex per particle: a point sprite of the particle's size in pixels.
        gl_Position = u_proj * vp;
        gl_PointSize = 2.0 * max(px, u_min_px);
        v_uv = vec2(0.0);
    } else {
        // A camera-facing quad, for particles too large for points.
        vec2 c = corners[gl_VertexID];
        float boost = px < u_min_px ? u_min_px / max(px, 1e-6) : 1.0;
        vp.xy += c * r * boost;
        gl_Position = u_proj * vp;
        v_uv = c;
    }
    v_color = a_color;
}
"#;

const SPRITE_FS: &str = r#"
in vec2 v_uv;
in vec4 v_color;
uniform float u_additive;
uniform float u_opaque;
uniform float u_points;
out vec4 o_color;
void main() {
    vec2 uv = u_points > 0.5 ? gl_PointCoord * 2.0 - 1.0 : v_uv;
    float d = dot(uv, uv);
    if (d > 1.0) discard;
    float a = u_opaque > 0.5 ? 1.0 : clamp(v_color.a, 0.0, 1.0) * (1.0 - smoothstep(0.35, 1.0, d));
    vec3 srgb = pow(max(v_color.rgb, vec3(0.0)), vec3(1.0 / 2.2));
    o_color = vec4(srgb * a, a * (1.0 - u_additive));
}
"#;

const FLAT_VS: &str = r#"
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_view;
uniform mat4 u_proj;
out vec4 v_color;
void main() {
    gl_Position = u_proj * u_view * vec4(a_pos, 1.0);
    v_color = a_color;
}
"#;

const FLAT_FS: &str = r#"
in vec4 v_color;
out vec4 o_color;
void main() { o_color = vec4(v_color.rgb * v_color.a, v_color.a); }
"#;

const SHADED_VS: &str = r#"
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_normal;
out vec3 v_color;
void main() {
    gl_Position = u_proj * u_view * vec4(a_pos, 1.0);
    v_normal = a_normal;
    v_color = a_color;
}
"#;

const SHADED_FS: &str = r#"
in vec3 v_normal;
in vec3 v_color;
out vec4 o_color;
void main() {
    vec3 l = normalize(vec3(0.4, 1.0, 0.3));
    float lambert = 0.25 + 0.75 * max(dot(normalize(v_normal), l), 0.0);
    o_color = vec4(pow(v_color * lambert, vec3(1.0 / 2.2)), 1.0);
}
"#;

unsafe fn program(gl: &glow::Context, vs: &str, fs: &str) -> Result<glow::Program, String> {
    unsafe {
        let p = gl.create_program()?;
        let mut shaders = Vec::new();
        for (kind, src) in [(glow::VERTEX_SHADER, vs), (glow::FRAGMENT_SHADER, fs)] {
            let s = gl.create_shader(kind)?;
            gl.shader_source(s, &format!("#version 330\n{src}"));
            gl.compile_shader(s);
            if !gl.get_shader_compile_status(s) {
                return Err(gl.get_shader_info_log(s));
            }
            gl.attach_shader(p, s);
            shaders.push(s);
        }
        gl.link_program(p);
        if !gl.get_program_link_status(p) {
            return Err(gl.get_program_info_log(p));
        }
        for s in shaders {
            gl.detach_shader(p, s);
            gl.delete_shader(s);
        }
        Ok(p)
    }
}

impl GlView {
    /// Compiles the shaders and makes the buffers.
    pub fn new(gl: &glow::Context) -> Result<Self, String> {
        unsafe {
            Ok(GlView {
                sprite: program(gl, SPRITE_VS, SPRITE_FS)?,
                flat: program(gl, FLAT_VS, FLAT_FS)?,
                shaded: program(gl, SHADED_VS, SHADED_FS)?,
                vao: gl.create_vertex_array()?,
                sprites: gl.create_buffer()?,
                lines: gl.create_buffer()?,
                triangles: gl.create_buffer()?,
            })
        }
    }

    /// Frees the GL objects.
    pub fn destroy(&self, gl: &glow::Context) {
        unsafe {
            for p in [self.sprite, self.flat, self.shaded] {
                gl.delete_program(p);
            }
            for b in [self.sprites, self.lines, self.triangles] {
                gl.delete_buffer(b);
            }
            gl.delete_vertex_array(self.vao);
        }
    }

    /// Draws the list into the current viewport (`size` in pixels).
    pub fn paint(&self, gl: &glow::Context, list: &DrawList, size: [f32; 2]) {
        unsafe {
            let bg = list.background;
            gl.clear_color(bg[0], bg[1], bg[2], 1.0);
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LEQUAL);
            gl.depth_mask(true);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.bind_vertex_array(Some(self.vao));
            let uniforms = |p: glow::Program| {
                gl.use_program(Some(p));
                let set = |name: &str, m: &Mat4| {
                    let loc = gl.get_uniform_location(p, name);
                    gl.uniform_matrix_4_f32_slice(loc.as_ref(), false, &m.to_cols_array());
                };
                set("u_view", &list.view);
                set("u_proj", &list.projection);
            };
            // Props: opaque, shaded, writing depth.
            if !list.triangles.is_empty() {
                gl.disable(glow::BLEND);
                uniforms(self.shaded);
                upload(gl, self.triangles, &list.triangles);
                attrib(gl, 0, 3, 9, 0, false);
                attrib(gl, 1, 3, 9, 3, false);
                attrib(gl, 2, 3, 9, 6, false);
                gl.draw_arrays(glow::TRIANGLES, 0, (list.triangles.len() / 9) as i32);
                gl.disable_vertex_attrib_array(2);
            }
            gl.enable(glow::BLEND);
            gl.blend_func(glow::ONE, glow::ONE_MINUS_SRC_ALPHA);
            // Colliders, gizmos, vectors: depth-tested lines.
            if !list.lines.is_empty() {
                uniforms(self.flat);
                upload(gl, self.lines, &list.lines);
                attrib(gl, 0, 3, 7, 0, false);
                attrib(gl, 1, 4, 7, 3, false);
                gl.draw_arrays(glow::LINES, 0, (list.lines.len() / 7) as i32);
            }
            // Particles: depth-tested against the props, not writing depth (they blend).
            if !list.sprites.is_empty() {
                if list.opaque {
                    gl.disable(glow::BLEND);
                    gl.depth_mask(true);
                } else {
                    gl.depth_mask(false);
                }
                uniforms(self.sprite);
                let loc = |n: &str| gl.get_uniform_location(self.sprite, n);
                gl.uniform_1_f32(loc("u_scale").as_ref(), list.size_scale);
                gl.uniform_1_f32(loc("u_min_px").as_ref(), list.min_pixels);
                gl.uniform_2_f32(loc("u_viewport").as_ref(), size[0], size[1]);
                gl.uniform_1_f32(loc("u_additive").as_ref(), if list.additive { 1.0 } else { 0.0 });
                gl.uniform_1_f32(loc("u_opaque").as_ref(), if list.opaque { 1.0 } else { 0.0 });
                upload(gl, self.sprites, &list.sprites);
                let n = (list.sprites.len() / 8) as i32;
                // Point sprites cost one vertex per particle; quads when some are too big for points.
                let points = list.max_pixels.max(list.min_pixels) < POINT_LIMIT;
                gl.uniform_1_f32(loc("u_points").as_ref(), if points { 1.0 } else { 0.0 });
                attrib(gl, 0, 4, 8, 0, !points);
                attrib(gl, 1, 4, 8, 4, !points);
                if points {
                    gl.enable(glow::PROGRAM_POINT_SIZE);
                    gl.draw_arrays(glow::POINTS, 0, n);
                    gl.disable(glow::PROGRAM_POINT_SIZE);
                } else {
                    gl.draw_arrays_instanced(glow::TRIANGLE_STRIP, 0, 4, n);
                }
                gl.vertex_attrib_divisor(0, 0);
                gl.vertex_attrib_divisor(1, 0);
            }
            gl.disable_vertex_attrib_array(0);
            gl.disable_vertex_attrib_array(1);
            gl.depth_mask(true);
            gl.disable(glow::DEPTH_TEST);
            gl.bind_vertex_array(None);
            gl.use_program(None);
        }
    }
}

/// Radius in pixels below which particles are drawn as point sprites (GL implementations
/// support point sizes of at least 64 pixels in practice; Mesa's up to 255).
const POINT_LIMIT: f32 = 30.0;

unsafe fn upload(gl: &glow::Context, buffer: glow::Buffer, data: &[f32]) {
    unsafe {
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(buffer));
        let bytes = std::slice::from_raw_parts(data.as_ptr().cast::<u8>(), std::mem::size_of_val(data));
        gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, bytes, glow::STREAM_DRAW);
    }
}

unsafe fn attrib(gl: &glow::Context, index: u32, size: i32, stride: i32, offset: i32, instanced: bool) {
    unsafe {
        gl.enable_vertex_attrib_array(index);
        gl.vertex_attrib_pointer_f32(index, size, glow::FLOAT, false, stride * 4, offset * 4);
        gl.vertex_attrib_divisor(index, u32::from(instanced));
    }
}

/// Appends the particles of a frame to `out` as sprites, back to front when `sort` (for alpha
/// blending), using `order` as scratch. Returns the largest diameter over distance to `eye`.
pub fn push_sprites(
    out: &mut Vec<f32>,
    order: &mut Vec<(f32, u32)>,
    frame: &crate::worker::Frame,
    eye: Vec3,
    sort: bool,
) -> f32 {
    out.clear();
    let widest =
        frame.positions.iter().zip(&frame.sizes).map(|(p, s)| s / (*p - eye).length().max(1e-3)).fold(0.0f32, f32::max);
    let n = frame.positions.len();
    out.reserve(n * 8);
    let mut push = |i: usize| {
        let p = frame.positions[i];
        let c = frame.colors[i];
        out.extend_from_slice(&[p.x, p.y, p.z, frame.sizes[i], c.x, c.y, c.z, c.w]);
    };
    if sort {
        order.clear();
        order.extend(frame.positions.iter().enumerate().map(|(i, p)| (-(*p - eye).length_squared(), i as u32)));
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, i) in order.iter() {
            push(i as usize);
        }
    } else {
        (0..n).for_each(push);
    }
    widest
}
