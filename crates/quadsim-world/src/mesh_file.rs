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

/// Reads an `.obj` or `.stl` file (by extension, case-insensitive). The error says what is wrong
/// and, for an unknown extension, which are allowed.
pub fn read_mesh(path: &Path) -> Result<MeshData, String> {
    std::fs::metadata(path).map_err(|e| format!("cannot read the mesh file: {e}"))?;
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let mesh = match extension.as_str() {
        "obj" => read_obj(path)?,
        "stl" => read_stl(path)?,
        other => {
            return Err(format!(
                "unknown mesh format `.{other}`; allowed: `.obj`, `.stl`"
            ));
        }
    };
    if mesh.triangles.is_empty() {
        return Err("the mesh has no triangles; allowed: at least one".into());
    }
    if let Some(v) = mesh
        .vertices
        .iter()
        .find(|v| v.iter().any(|x| !x.is_finite()))
    {
        return Err(format!(
            "vertex {v:?} is not finite; allowed: finite numbers"
        ));
    }
    let n = mesh.vertices.len() as u32;
    if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&i| i >= n)) {
        return Err(format!(
            "triangle {t:?} names a vertex beyond the {n} the file has"
        ));
    }
    Ok(mesh)
}

fn read_obj(path: &Path) -> Result<MeshData, String> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..tobj::LoadOptions::default()
    };
    let (models, _materials) = tobj::load_obj(path, &options).map_err(|e| e.to_string())?;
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

fn read_stl(path: &Path) -> Result<MeshData, String> {
    let mut file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let stl = stl_io::read_stl(&mut file).map_err(|e| e.to_string())?;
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
