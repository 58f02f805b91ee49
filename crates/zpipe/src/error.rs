//! The library's one error type.

use crate::camera::CameraError;
use crate::fixed::MAX_IMAGE_SIZE;
use crate::mesh::MeshError;

/// Everything that can go wrong in `zpipe`, split by who is at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    // The caller asked for something the pipeline cannot do.
    /// An image side outside `1..=MAX_IMAGE_SIZE`.
    #[error("image size {width}×{height} is outside 1..={MAX_IMAGE_SIZE}")]
    ImageSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// A tile size that is not a power of two in `8..=1024`.
    #[error("tile size {0} is not a power of two in 8..=1024")]
    TileSize(u32),
    /// A sample count the pipeline does not implement.
    #[error("{0} samples per pixel are not supported (1, 2, 4, 8 or 16)")]
    Samples(u32),
    /// A vertex buffer whose triangles refer past its vertices.
    #[error("triangle {triangle} uses vertex {index}, but there are only {len}")]
    VertexIndex {
        /// 0-based triangle.
        triangle: usize,
        /// The bad index.
        index: u32,
        /// Number of vertices.
        len: usize,
    },
    /// Shared positions that do not match their vertex buffer's triangles.
    #[error("{0} position triangles for a vertex buffer of {1} triangles")]
    SharedPositions(usize, usize),
    /// A pass that resolves visibility, of more draws or triangles than its visibility ids can
    /// number (a pass shaded forward numbers none and is never refused so).
    #[error(
        "a pass of {draws} draws and {triangles} triangles takes {chunks} chunks of triangles, over the {max} that \
         a pass can number; draw it in several passes (or fewer, larger draws)"
    )]
    PassTooLarge {
        /// Draws in the pass.
        draws: usize,
        /// Triangles submitted.
        triangles: usize,
        /// Chunks they take.
        chunks: usize,
        /// The most chunks a pass can have.
        max: usize,
    },
    /// An explicit triangle order naming a triangle the pass does not have.
    #[error("entry {index} of the triangle order names a triangle the pass does not have")]
    TriangleRef {
        /// 0-based entry of the order.
        index: usize,
    },

    // The scene's data cannot be rendered.
    /// An object's mesh is unusable.
    #[error("object {object}: {source}")]
    Mesh {
        /// 0-based object index.
        object: usize,
        /// What is wrong with the mesh.
        source: MeshError,
    },
    /// A texture-mapping shader on an object without the texture it maps.
    #[error("object {object}: shader \"{shader}\" needs material.{key}")]
    MissingTexture {
        /// 0-based object index.
        object: usize,
        /// The shader's name.
        shader: &'static str,
        /// The material key of the texture, e.g. `height_map`.
        key: &'static str,
    },
    /// A scene of more objects, or triangles, than one frame can number (its pass would be
    /// [`Error::PassTooLarge`]).
    #[error(
        "the scene's {objects} objects ({triangles} triangles) take {chunks} chunks of triangles, over the {max} \
         that a frame can number; merge objects into fewer meshes"
    )]
    SceneTooLarge {
        /// Objects in the scene.
        objects: usize,
        /// Their triangles.
        triangles: usize,
        /// Chunks they take.
        chunks: usize,
        /// The most chunks a pass can have.
        max: usize,
    },
    /// The wireframe overlay over the wireframe shader, which leaves no surface to draw on.
    #[error("the wireframe overlay draws on a shaded surface, and shader \"wireframe\" draws only edges")]
    OverlayOnWireframe,
    /// The camera is unusable.
    #[error("camera: {0}")]
    Camera(#[from] CameraError),
}
