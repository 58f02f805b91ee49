//! One raster case: a small image, a tile size, a cull mode and up to a few clip-space
//! triangles given as raw `f32` bit patterns, drawn by the tiled and the reference rasterizer,
//! which must agree bit for bit.
//!
//! Shared by `tests/regression.rs` and the `raster` fuzz target (`fuzz/fuzz_targets/raster.rs`
//! includes this file), so a saved fuzz input runs through exactly the code that found it.
//!
//! # Text form
//!
//! A case is stored as text, one statement per line; blank lines and lines starting with `#`
//! are ignored:
//!
//! ```text
//! size 17 5                 # width height, each 1..=64
//! tile 8                    # the tiled rasterizer's tile size (the reference uses 64)
//! cull none                 # none, back or front
//! triangle 3f800000 ...     # 12 f32 bit patterns in hex: x y z w of vertex 0, 1, 2
//! ```
//!
//! `size`, `tile` and `cull` may be left out (16 × 16, 8, none); `triangle` may repeat.

use glam::{Vec3, Vec4};
use zpipe::{
    Clear, ClipVertex, CullMode, Draw, Flat, Fragment, Framebuffer, Order, Pass, Pipeline, RasterState, Rasterizer,
    Shader, VertexBuffer,
};

/// The largest image side of a case.
pub const MAX_SIDE: u32 = 64;

/// The most triangles a case may hold.
pub const MAX_TRIANGLES: usize = 8;

/// The tile sizes a case may ask of the tiled rasterizer.
pub const TILE_SIZES: [u32; 4] = [8, 16, 32, 64];

/// The reference rasterizer's framebuffer tile size: a different layout from most cases, so
/// the comparison also checks that the tile size never changes a bit.
const REFERENCE_TILE_SIZE: u32 = 64;

/// A triangle as the raw bits of its clip-space vertices, `[x, y, z, w]` each.
pub type TriangleBits = [[u32; 4]; 3];

/// One raster case.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RasterCase {
    /// Image width in pixels, `1..=MAX_SIDE`.
    pub width: u32,
    /// Image height in pixels, `1..=MAX_SIDE`.
    pub height: u32,
    /// The tiled rasterizer's tile size, one of [`TILE_SIZES`].
    pub tile_size: u32,
    /// Face culling.
    pub cull: CullMode,
    /// The triangles, at most [`MAX_TRIANGLES`].
    pub triangles: Vec<TriangleBits>,
}

impl Default for RasterCase {
    fn default() -> Self {
        Self { width: 16, height: 16, tile_size: 8, cull: CullMode::None, triangles: Vec::new() }
    }
}

/// The name of a cull mode in the text form.
fn cull_name(cull: CullMode) -> &'static str {
    match cull {
        CullMode::None => "none",
        CullMode::Back => "back",
        CullMode::Front => "front",
    }
}

impl RasterCase {
    /// Reads the text form (see the module documentation).
    ///
    /// # Errors
    /// A message naming the line for anything that is not exactly right.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut case = Self::default();
        for (number, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            let mut words = line.split_whitespace();
            let Some(keyword) = words.next() else { continue };
            let words: Vec<&str> = words.collect();
            let bad = |what: &str| format!("line {}: {what}: {line:?}", number + 1);
            let integer = |word: &str| word.parse::<u32>().map_err(|_| bad("expected an integer"));
            match (keyword, words.as_slice()) {
                ("size", [w, h]) => (case.width, case.height) = (integer(w)?, integer(h)?),
                ("tile", [t]) => case.tile_size = integer(t)?,
                ("cull", ["none"]) => case.cull = CullMode::None,
                ("cull", ["back"]) => case.cull = CullMode::Back,
                ("cull", ["front"]) => case.cull = CullMode::Front,
                ("triangle", bits) if bits.len() == 12 => {
                    let mut triangle = [[0u32; 4]; 3];
                    for (slot, word) in triangle.iter_mut().flatten().zip(bits) {
                        *slot = u32::from_str_radix(word, 16).map_err(|_| bad("expected hex f32 bits"))?;
                    }
                    case.triangles.push(triangle);
                }
                _ => return Err(bad("expected size W H, tile T, cull none|back|front or triangle and 12 hex words")),
            }
        }
        case.validate()?;
        Ok(case)
    }

    /// Every case saved in `folder` (one file each, in the text form), by file name, sorted.
    ///
    /// # Panics
    /// If the folder or a file cannot be read or parsed, or the folder holds no case.
    #[must_use]
    pub fn saved(folder: &std::path::Path) -> Vec<(String, Self)> {
        let mut paths: Vec<std::path::PathBuf> = std::fs::read_dir(folder)
            .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
            .map(|entry| entry.expect("a readable folder entry").path())
            .filter(|path| path.is_file())
            .collect();
        paths.sort();
        assert!(!paths.is_empty(), "no cases in {}", folder.display());
        paths
            .into_iter()
            .map(|path| {
                let name = path.file_name().expect("a file name").to_string_lossy().into_owned();
                let text = std::fs::read_to_string(&path).expect("a readable case");
                let case = Self::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
                (name, case)
            })
            .collect()
    }

    /// The text form, which [`RasterCase::parse`] reads back to the same case.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut text =
            format!("size {} {}\ntile {}\ncull {}\n", self.width, self.height, self.tile_size, cull_name(self.cull));
        for triangle in &self.triangles {
            let words: Vec<String> = triangle.iter().flatten().map(|bits| format!("{bits:08x}")).collect();
            text += &format!("triangle {}\n", words.join(" "));
        }
        text
    }

    /// Whether the case is within the limits above.
    ///
    /// # Errors
    /// What is out of range.
    pub fn validate(&self) -> Result<(), String> {
        let sides = 1..=MAX_SIDE;
        if !sides.contains(&self.width) || !sides.contains(&self.height) {
            return Err(format!("size {}×{} is outside 1..={MAX_SIDE}", self.width, self.height));
        }
        if !TILE_SIZES.contains(&self.tile_size) {
            return Err(format!("tile size {} is not one of {TILE_SIZES:?}", self.tile_size));
        }
        if self.triangles.len() > MAX_TRIANGLES {
            return Err(format!("{} triangles, at most {MAX_TRIANGLES}", self.triangles.len()));
        }
        Ok(())
    }

    /// The triangles as clip-space positions.
    fn positions(&self) -> Vec<[Vec4; 3]> {
        self.triangles.iter().map(|t| t.map(|v| Vec4::from_array(v.map(f32::from_bits)))).collect()
    }

    /// Draws the case with `rasterizer` into a framebuffer with tiles of `tile_size`.
    fn render(&self, rasterizer: Rasterizer, tile_size: u32) -> Framebuffer {
        let vertices = self
            .positions()
            .iter()
            .zip(1u32..)
            .flat_map(|(triangle, id)| triangle.map(|position| ClipVertex { position, varyings: Flat(id) }))
            .collect();
        let indices = (0..self.triangles.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
        let buffer = VertexBuffer::new(vertices, indices).expect("indices are built from the vertex count");
        let draws = [Draw::new(&IdShader, &buffer)];
        let state = RasterState::Z_BUFFER.with_cull(self.cull);
        let pass = Pass { draws: &draws, order: Order::Submission, state, clear: Some(CLEAR) };
        let mut framebuffer =
            Framebuffer::with_tile_size(self.width, self.height, tile_size).expect("valid image and tile size");
        Pipeline::new(rasterizer).run(&mut framebuffer, &pass).expect("submission order names only existing triangles");
        framebuffer
    }

    /// Draws the case with both rasterizers.
    ///
    /// # Panics
    /// If the pipeline panics, or any pixel's depth or colour differs in any bit between the
    /// tiled and the reference rasterizer.
    pub fn check(&self) {
        self.validate().expect("a valid case");
        let tiled = self.render(Rasterizer::Tiled, self.tile_size);
        let reference = self.render(Rasterizer::Reference, REFERENCE_TILE_SIZE);
        for y in 0..self.height {
            for x in 0..self.width {
                let (dt, dr) = (tiled.depth(x, y), reference.depth(x, y));
                let (ct, cr) = (tiled.color(x, y), reference.color(x, y));
                assert!(
                    dt.to_bits() == dr.to_bits(),
                    "depth differs at ({x}, {y}): tiled {dt:e} ({:08x}), reference {dr:e} ({:08x})\n{}",
                    dt.to_bits(),
                    dr.to_bits(),
                    self.to_text()
                );
                assert!(
                    ct.to_array().map(f32::to_bits) == cr.to_array().map(f32::to_bits),
                    "colour (triangle id, facing) differs at ({x}, {y}): tiled {ct}, reference {cr}\n{}",
                    self.to_text()
                );
            }
        }
    }
}

/// The background: no triangle has id 0.
const CLEAR: Clear = Clear { color: Vec3::ZERO, depth: 1.0 };

/// Passes clip-space vertices through and colours each fragment with its triangle's id
/// (negated on back faces), so coverage, depth-test winners and facing all show.
#[derive(Clone, Copy, Debug)]
struct IdShader;

impl Shader for IdShader {
    type Vertex = ClipVertex<Flat<u32>>;
    type Varyings = Flat<u32>;

    fn vertex(&self, vertex: &ClipVertex<Flat<u32>>) -> ClipVertex<Flat<u32>> {
        *vertex
    }

    fn fragment(&self, fragment: &Fragment<Flat<u32>>) -> Option<Vec3> {
        let Flat(id) = fragment.varyings;
        let id = id as f32;
        Some(Vec3::new(if fragment.front_facing { id } else { -id }, 0.0, 0.0))
    }
}
