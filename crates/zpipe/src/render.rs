//! Rendering a [`Scene`]: choose the shader, build vertex buffers once, then draw frames.
//!
//! [`SceneRenderer::new`] does the per-scene work (normals, vertex buffers, matrices,
//! the painter's sort); [`SceneRenderer::render`] draws one frame into a framebuffer it keeps,
//! so frame after frame reuses every buffer.

use glam::{DMat3, DMat4, Vec3};
use smallvec::SmallVec;

use crate::camera::Camera;
use crate::draw::{Draw, Order, Pass, PassStats, Pipeline, Rasterizer, TriangleRef, VertexBuffer};
use crate::framebuffer::Framebuffer;
use crate::mesh::{FlatVertex, MeshError};
use crate::resolve::{self, Encoding};
use crate::scene::{Frequency, Lighting, Object, Scene, ShaderKind, Visibility};
use crate::shader::Shader;
use crate::shading::{
    BlinnPhong, Bump, DepthGrey, Displacement, HeightMap, NormalColor, NormalMapped, PerPixel, PerTriangle, PerVertex,
    Spaces, Surface, TextureColor, TextureMaps, Textured, TexturedSurface, Unlit, WireVertex, Wireframe,
    wire_vertex_buffer,
};
use crate::state::{Clear, DepthMode, RasterState};
use crate::{Error, painter};

/// A scene prepared for drawing, with the framebuffer it draws into.
pub struct SceneRenderer {
    framebuffer: Framebuffer,
    clear: Clear,
    encoding: Encoding,
    triangles: usize,
    frame: Box<dyn Frame>,
    stats: PassStats,
}

impl std::fmt::Debug for SceneRenderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneRenderer").field("framebuffer", &self.framebuffer).finish_non_exhaustive()
    }
}

impl SceneRenderer {
    /// Prepares `scene` for drawing with the tiled rasterizer.
    ///
    /// # Errors
    /// [`Error`] for an image size or sample count the pipeline does not support, an unusable
    /// camera, an object whose mesh lacks what its normals mode needs, or more objects or
    /// triangles than a frame can number ([`Error::SceneTooLarge`]).
    pub fn new(scene: &Scene) -> Result<Self, Error> {
        Self::with_options(scene, Rasterizer::Tiled, crate::framebuffer::DEFAULT_TILE_SIZE)
    }

    /// Prepares `scene` for drawing with a given rasterizer and tile size.
    ///
    /// # Errors
    /// As [`SceneRenderer::new`], and [`Error::TileSize`].
    pub fn with_options(scene: &Scene, rasterizer: Rasterizer, tile_size: u32) -> Result<Self, Error> {
        let image = scene.image;
        scene.animation.camera(scene.camera).validate()?;
        check_textures(scene)?;
        if scene.render.wireframe && scene.render.shader == ShaderKind::Wireframe {
            return Err(Error::OverlayOnWireframe);
        }
        Ok(Self {
            framebuffer: Framebuffer::multisampled(image.width, image.height, tile_size, image.samples)?,
            clear: Clear { color: image.background, depth: 1.0 },
            encoding: scene.render.output,
            triangles: scene.triangle_count(),
            frame: prepare(&Context::new(scene), rasterizer)?,
            stats: PassStats::default(),
        })
    }

    /// Draws one frame: clear, then the whole pipeline for every object.
    pub fn render(&mut self) -> &Framebuffer {
        self.stats = self.frame.draw(&mut self.framebuffer, self.clear);
        &self.framebuffer
    }

    /// What the last frame did and where its time went.
    #[must_use]
    pub fn stats(&self) -> PassStats {
        self.stats
    }

    /// The framebuffer as drawn by the last [`SceneRenderer::render`].
    #[must_use]
    pub fn framebuffer(&self) -> &Framebuffer {
        &self.framebuffer
    }

    /// The last frame as row-major RGB8, row 0 at the top.
    pub fn to_rgb8(&self, out: &mut Vec<u8>) {
        resolve::to_rgb8(&self.framebuffer, self.encoding, out);
    }

    /// The background as it appears in the RGB8 output.
    #[must_use]
    pub fn background_rgb8(&self) -> [u8; 3] {
        resolve::encode(self.clear.color, self.encoding)
    }

    /// Triangles in the scene.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles
    }
}

/// Every object has the texture the scene's shader maps.
fn check_textures(scene: &Scene) -> Result<(), Error> {
    let shader = scene.render.shader;
    let (key, has): (_, fn(&TextureMaps) -> bool) = match shader {
        ShaderKind::Texture => ("texture", |m| m.diffuse.is_some()),
        ShaderKind::Bump | ShaderKind::Displacement => ("height_map", |m| m.height.is_some()),
        ShaderKind::NormalMap => ("normal_map", |m| m.normal.is_some()),
        _ => return Ok(()),
    };
    match scene.objects.iter().position(|o| !has(&o.maps)) {
        Some(object) => Err(Error::MissingTexture { object, shader: shader.name(), key }),
        None => Ok(()),
    }
}

/// A prepared scene, with its shader type erased: one dynamic call per frame.
trait Frame: Send + Sync {
    fn draw(&mut self, target: &mut Framebuffer, clear: Clear) -> PassStats;
}

/// The objects of a scene, each with its shader and vertex buffer, the pass state, and the
/// wireframe overlay if the scene asks for it.
struct Prepared<S: Shader> {
    objects: Vec<(S, VertexBuffer<S::Vertex>)>,
    painter_order: Option<Vec<TriangleRef>>,
    state: RasterState,
    pipeline: Pipeline<S::Varyings>,
    overlay: Option<Overlay>,
}

impl<S: Shader + Send> Frame for Prepared<S>
where
    S::Vertex: Send + Sync,
{
    fn draw(&mut self, target: &mut Framebuffer, clear: Clear) -> PassStats {
        let (objects, painter_order, state) = (&self.objects, self.painter_order.as_deref(), self.state);
        let pipeline = &mut self.pipeline;
        let mut stats = with_pass((objects, painter_order, state), Some(clear), |pass| pipeline.run(target, pass))
            .expect("a pass validated when the scene was prepared");
        if let Some(overlay) = &mut self.overlay {
            stats += overlay.draw(target);
        }
        stats
    }
}

/// The wireframe overlay: a second pass over the same triangles with the wireframe shader,
/// testing depth `EQUAL`. The same triangles set up to the same depths bit for bit, so
/// exactly the edges of the surface the first pass left visible are drawn, with no offset
/// (ARCHITECTURE.md, "The wireframe overlay").
struct Overlay {
    objects: Vec<(Wireframe, VertexBuffer<WireVertex>)>,
    state: RasterState,
    pipeline: Pipeline<<Wireframe as Shader>::Varyings>,
}

impl Overlay {
    /// The overlay of every object of `ctx`'s scene, over a pass drawn with `shaded`.
    fn new(ctx: &Context<'_>, shaded: RasterState, rasterizer: Rasterizer) -> Self {
        let color = ctx.scene.render.wireframe_color;
        let objects =
            ctx.scene.objects.iter().map(|o| (ctx.wireframe(o, color), wire_vertex_buffer(&o.mesh))).collect();
        // Culled as the surface was: a triangle culled there left no depth to match.
        let state = RasterState::OVERLAY.with_cull(shaded.cull).with_antialias(shaded.antialias);
        Self { objects, state, pipeline: Pipeline::new(rasterizer) }
    }

    /// Draws the edges over `target`. Every line has one colour, so the order of the
    /// triangles cannot matter, even where two pass the test on one sample.
    fn draw(&mut self, target: &mut Framebuffer) -> PassStats {
        let pipeline = &mut self.pipeline;
        with_pass((&self.objects, None, self.state), None, |pass| pipeline.run(target, pass))
            .expect("a pass validated when the scene was prepared")
    }
}

/// A pass's objects, each a shader and its vertex buffer, the order of their triangles if
/// not submission order, and the state.
type PassParts<'a, S> = (&'a [(S, VertexBuffer<<S as Shader>::Vertex>)], Option<&'a [TriangleRef]>, RasterState);

/// Calls `f` with the pass that draws `parts` over `clear`.
fn with_pass<S: Shader, T>(
    (objects, order, state): PassParts<'_, S>,
    clear: Option<Clear>,
    f: impl FnOnce(&Pass<'_, S>) -> T,
) -> T {
    let draws: SmallVec<[Draw<'_, S>; INLINE_DRAWS]> = objects.iter().map(|(s, buffer)| Draw::new(s, buffer)).collect();
    let order = order.map_or(Order::Submission, Order::Explicit);
    f(&Pass { draws: &draws, order, state, clear })
}

/// Objects whose draw list a frame keeps on the stack: up to this many, a steady-state
/// frame allocates nothing (the draws borrow the prepared objects, so they cannot be kept).
const INLINE_DRAWS: usize = 16;

/// The per-scene matrices and settings the shaders are made from, with the turntable applied.
struct Context<'a> {
    scene: &'a Scene,
    camera: Camera,
    view: DMat4,
    projection: DMat4,
}

/// Which space a surface's positions and normals are in.
#[derive(Clone, Copy)]
enum Space {
    World,
    View,
}

impl<'a> Context<'a> {
    fn new(scene: &'a Scene) -> Self {
        let aspect = f64::from(scene.image.width) / f64::from(scene.image.height);
        let camera = scene.animation.camera(scene.camera);
        Self { scene, camera, view: camera.view(), projection: camera.projection(aspect) }
    }

    /// An object's model matrix, on the turntable.
    fn model(&self, object: &Object) -> DMat4 {
        self.scene.animation.model(object.transform.matrix())
    }

    /// Matrices built in `f64` and rounded to `f32` once, like the reference renderer.
    fn spaces(&self, object: &Object, space: Space) -> Spaces {
        let model = self.model(object);
        let model_view = self.view * model;
        let shading = match space {
            Space::World => model,
            Space::View => model_view,
        };
        Spaces {
            clip: (self.projection * model_view).as_mat4(),
            shading: shading.as_mat4(),
            normal: DMat3::from_mat4(shading).inverse().transpose().as_mat3(),
        }
    }

    /// The wireframe shader of an object, its lines in `color`.
    fn wireframe(&self, object: &Object, color: Vec3) -> Wireframe {
        let size = (self.scene.image.width, self.scene.image.height);
        Wireframe { clip: self.spaces(object, Space::View).clip, size, color }
    }

    fn blinn_phong(&self, object: &Object) -> BlinnPhong {
        let render = &self.scene.render;
        BlinnPhong {
            material: object.material,
            lights: self.scene.lights.clone(),
            viewer: self.camera.eye.as_vec3(),
            ambient: render.ambient,
            ambient_per_light: render.ambient_per_light,
        }
    }
}

/// Picks the shader for the scene's surface and frequency.
fn prepare(ctx: &Context<'_>, rasterizer: Rasterizer) -> Result<Box<dyn Frame>, Error> {
    let render = &ctx.scene.render;
    let camera = &ctx.camera;
    let lighting = match render.lighting {
        Lighting::World => Space::World,
        Lighting::Games101 => Space::View,
    };
    let (frequency, r) = (render.frequency, rasterizer);
    match render.shader {
        ShaderKind::BlinnPhong => at_frequency(ctx, frequency, lighting, r, |o| ctx.blinn_phong(o)),
        ShaderKind::Normal => at_frequency(ctx, frequency, Space::View, r, |_| NormalColor),
        ShaderKind::Depth => {
            let grey = DepthGrey { near: camera.near as f32, far: camera.far as f32 };
            at_frequency(ctx, frequency, Space::View, r, move |_| grey)
        }
        // A constant is the same at every frequency; interpolating it could only add rounding.
        ShaderKind::Unlit => {
            let frequency = if frequency == Frequency::Flat { Frequency::Flat } else { Frequency::Phong };
            at_frequency(ctx, frequency, Space::View, r, |o| Unlit { color: o.material.kd })
        }
        // Lines have no shading frequency.
        ShaderKind::Wireframe => {
            build(ctx, r, |o| Ok(wire_vertex_buffer(&o.mesh)), |o| ctx.wireframe(o, o.material.kd))
        }
        ShaderKind::Texture => textured(ctx, lighting, r, |o| TextureColor {
            lighting: ctx.blinn_phong(o),
            diffuse: o.maps.diffuse.clone(),
            sampler: o.maps.sampler,
        }),
        // Like `normal`, the bumped normal is shown in view space.
        ShaderKind::Bump => textured(ctx, Space::View, r, |o| Bump { height: height_map(o) }),
        ShaderKind::Displacement => {
            textured(ctx, lighting, r, |o| Displacement { height: height_map(o), lighting: ctx.blinn_phong(o) })
        }
        ShaderKind::NormalMap => textured(ctx, lighting, r, |o| NormalMapped {
            lighting: ctx.blinn_phong(o),
            normal: o.maps.normal.clone(),
            diffuse: o.maps.diffuse.clone(),
            sampler: o.maps.sampler,
        }),
    }
}

fn height_map(o: &Object) -> HeightMap {
    HeightMap { texture: o.maps.height.clone(), sampler: o.maps.sampler }
}

/// A texture-mapping surface, always per pixel; a mesh needs texture coordinates only when
/// its object has a texture.
fn textured<F: TexturedSurface + Send + 'static>(
    ctx: &Context<'_>,
    space: Space,
    rasterizer: Rasterizer,
    surface: impl Fn(&Object) -> F,
) -> Result<Box<dyn Frame>, Error> {
    let buffer = |o: &Object| o.mesh.textured_vertex_buffer(o.normals, o.maps.any());
    build(ctx, rasterizer, buffer, |o| Textured { spaces: ctx.spaces(o, space), surface: surface(o) })
}

fn at_frequency<F: Surface + Send + 'static>(
    ctx: &Context<'_>,
    frequency: Frequency,
    space: Space,
    rasterizer: Rasterizer,
    surface: impl Fn(&Object) -> F,
) -> Result<Box<dyn Frame>, Error> {
    let smooth = |o: &Object| o.mesh.vertex_buffer(o.normals);
    let flat = |o: &Object| Ok::<VertexBuffer<FlatVertex>, MeshError>(o.mesh.flat_vertex_buffer());
    match frequency {
        Frequency::Phong => {
            build(ctx, rasterizer, smooth, |o| PerPixel { spaces: ctx.spaces(o, space), surface: surface(o) })
        }
        Frequency::Gouraud => {
            build(ctx, rasterizer, smooth, |o| PerVertex { spaces: ctx.spaces(o, space), surface: surface(o) })
        }
        Frequency::Flat => {
            build(ctx, rasterizer, flat, |o| PerTriangle { spaces: ctx.spaces(o, space), surface: surface(o) })
        }
    }
}

fn build<S>(
    ctx: &Context<'_>,
    rasterizer: Rasterizer,
    buffer: impl Fn(&Object) -> Result<VertexBuffer<S::Vertex>, MeshError>,
    shader: impl Fn(&Object) -> S,
) -> Result<Box<dyn Frame>, Error>
where
    S: Shader + Send + 'static,
    S::Vertex: Send + Sync,
{
    let scene = ctx.scene;
    let objects = scene
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| Ok((shader(o), buffer(o).map_err(|source| Error::Mesh { object: i, source })?)))
        .collect::<Result<Vec<_>, Error>>()?;
    let (state, painter_order) = match scene.render.visibility {
        Visibility::ZBuffer => (RasterState::Z_BUFFER, None),
        Visibility::Painter => {
            let meshes: Vec<_> = scene.objects.iter().map(|o| (ctx.view * ctx.model(o), &*o.mesh)).collect();
            (RasterState::PAINTER, Some(painter::back_to_front(&meshes)))
        }
    };
    let state = state.with_cull(scene.render.cull).with_antialias(scene.render.antialias);
    let overlay = scene.render.wireframe.then(|| Overlay::new(ctx, state, rasterizer));
    // The overlay matches the depth of the surface each sample shows, which the painter's
    // algorithm must then write (its last fragment is the one shown, so it writes that).
    let state = if overlay.is_some() { state.with_depth(DepthMode { write: true, ..state.depth }) } else { state };
    // Every frame draws the same passes: one that the pipeline would refuse is refused here,
    // before any frame, in the scene's terms (a draw per object).
    let in_scene_terms = |e| match e {
        Error::PassTooLarge { draws, triangles, chunks, max } => {
            Error::SceneTooLarge { objects: draws, triangles, chunks, max }
        }
        e => e,
    };
    with_pass((&objects, painter_order.as_deref(), state), None, |pass| pass.validate()).map_err(in_scene_terms)?;
    if let Some(o) = &overlay {
        with_pass((&o.objects, None, o.state), None, |pass| pass.validate()).map_err(in_scene_terms)?;
    }
    Ok(Box::new(Prepared { objects, painter_order, state, pipeline: Pipeline::new(rasterizer), overlay }))
}
