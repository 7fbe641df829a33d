//! Triangle meshes from Wavefront OBJ (tobj) and STL (stl_io) files.

use std::path::Path;

/// A triangle mesh as read from a file, in the file's units.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshData {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// Why a mesh file cannot be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The file cannot be read.
    #[error("cannot read the mesh file: {0}")]
    Io(#[from] std::io::Error),
    /// Neither `.obj` nor `.stl`.
    #[error("unknown mesh format `.{extension}`; allowed: `.obj`, `.stl`")]
    UnknownFormat {
        /// The file's extension, lower case.
        extension: String,
    },
    /// The OBJ or STL parser's complaint.
    #[error("{0}")]
    Parse(String),
    /// No triangle at all.
    #[error("the mesh has no triangles; allowed: at least one")]
    NoTriangles,
    /// A vertex with a NaN or an infinity.
    #[error("vertex {vertex:?} is not finite; allowed: finite numbers")]
    NonFiniteVertex {
        /// The vertex, m.
        vertex: [f64; 3],
    },
    /// A triangle naming a vertex the file does not have.
    #[error("triangle {triangle:?} names a vertex beyond the {vertices} the file has")]
    BadIndex {
        /// The triangle's vertex indices.
        triangle: [u32; 3],
        /// How many vertices the file has.
        vertices: u32,
    },
}

/// Reads an `.obj` or `.stl` file (by extension, case-insensitive). The error says what is wrong
/// and, for an unknown extension, which are allowed.
pub fn read_mesh(path: &Path) -> Result<MeshData, MeshError> {
    std::fs::metadata(path)?;
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let mesh = match extension.as_str() {
        "obj" => read_obj(path)?,
        "stl" => read_stl(path)?,
        other => {
            return Err(MeshError::UnknownFormat {
                extension: other.to_string(),
            });
        }
    };
    if mesh.triangles.is_empty() {
        return Err(MeshError::NoTriangles);
    }
    if let Some(v) = mesh
        .vertices
        .iter()
        .find(|v| v.iter().any(|x| !x.is_finite()))
    {
        return Err(MeshError::NonFiniteVertex { vertex: *v });
    }
    let n = mesh.vertices.len() as u32;
    if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&i| i >= n)) {
        return Err(MeshError::BadIndex {
            triangle: *t,
            vertices: n,
        });
    }
    Ok(mesh)
}

fn read_obj(path: &Path) -> Result<MeshData, MeshError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..tobj::LoadOptions::default()
    };
    let (models, _materials) =
        tobj::load_obj(path, &options).map_err(|e| MeshError::Parse(e.to_string()))?;
    let mut mesh = MeshData {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for model in models {
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(
            model
                .mesh
                .positions
                .chunks_exact(3)
                .map(|p| [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])]),
        );
        mesh.triangles.extend(
            model
                .mesh
                .indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
    }
    Ok(mesh)
}

fn read_stl(path: &Path) -> Result<MeshData, MeshError> {
    let mut file = std::fs::File::open(path)?;
    let stl = stl_io::read_stl(&mut file).map_err(|e| MeshError::Parse(e.to_string()))?;
    Ok(MeshData {
        vertices: stl
            .vertices
            .iter()
            .map(|v| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])])
            .collect(),
        triangles: stl
            .faces
            .iter()
            .map(|f| {
                [
                    f.vertices[0] as u32,
                    f.vertices[1] as u32,
                    f.vertices[2] as u32,
                ]
            })
            .collect(),
    })
}
