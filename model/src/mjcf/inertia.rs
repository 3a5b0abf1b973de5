//! Mass properties of MJCF geoms, as MuJoCo's compiler infers a body's
//! inertia when the body has no `<inertial>`: solid primitives by their
//! closed-form volume and inertia, meshes (OBJ, STL) by signed tetrahedra
//! from the centroid of their faces (MuJoCo's default, `legacy`), each geom
//! placed in the body frame and summed with the parallel-axis term.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};

use crate::inertia::Inertia;

/// A mesh's volume, centre and inertia about that centre at unit density,
/// in the mesh's own frame (after `scale`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct MeshProps {
    pub volume: f64,
    pub com: Vector3<f64>,
    /// About `com`, for density 1.
    pub inertia: Matrix3<f64>,
}

/// Vertices and triangles of a mesh.
pub(super) struct TriMesh {
    pub vertices: Vec<Vector3<f64>>,
    pub triangles: Vec<[usize; 3]>,
}

/// Reads an STL (binary or ASCII) or OBJ file.
pub(super) fn load_mesh(path: &Path) -> Result<TriMesh, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "stl" => {
            let mut f = std::fs::File::open(path).map_err(|e| format!("cannot be read: {e}"))?;
            let mesh =
                stl_io::read_stl(&mut f).map_err(|e| format!("is not a valid STL file: {e}"))?;
            Ok(TriMesh {
                vertices: mesh
                    .vertices
                    .iter()
                    .map(|v| Vector3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                    .collect(),
                triangles: mesh.faces.iter().map(|f| f.vertices).collect(),
            })
        }
        "obj" => {
            let opts = tobj::LoadOptions {
                triangulate: true,
                single_index: false,
                ignore_points: true,
                ignore_lines: true,
            };
            let (models, _) = tobj::load_obj(path, &opts).map_err(|e| match e {
                tobj::LoadError::OpenFileFailed => "cannot be read".to_string(),
                e => format!("is not a valid OBJ file: {e}"),
            })?;
            let mut out = TriMesh {
                vertices: Vec::new(),
                triangles: Vec::new(),
            };
            for m in models {
                let base = out.vertices.len();
                let p = &m.mesh.positions;
                out.vertices.extend(
                    p.chunks_exact(3)
                        .map(|c| Vector3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
                );
                for t in m.mesh.indices.chunks_exact(3) {
                    let tri = [
                        base + t[0] as usize,
                        base + t[1] as usize,
                        base + t[2] as usize,
                    ];
                    if tri.iter().any(|&i| i >= out.vertices.len()) {
                        return Err("is not a valid OBJ file: a face names a missing vertex".into());
                    }
                    out.triangles.push(tri);
                }
            }
            Ok(out)
        }
        _ => Err(format!(
            "has extension \"{}\"; symdyn reads STL and OBJ meshes for inertia",
            ext.escape_debug()
        )),
    }
}

/// Volume, centre and unit-density inertia of a scaled mesh as MuJoCo's
/// `legacy` mode computes them: the centre from tetrahedra on the
/// area-weighted centroid of the faces, then volume and inertia from
/// tetrahedra on that centre, each tetrahedron counted with the absolute
/// value of its volume (exact for a closed convex mesh, over-counting for a
/// non-convex one).
pub(super) fn mesh_props(mesh: &TriMesh, scale: [f64; 3]) -> Result<MeshProps, String> {
    let s = Vector3::from(scale);
    let v: Vec<Vector3<f64>> = mesh.vertices.iter().map(|p| p.component_mul(&s)).collect();
    if mesh.triangles.is_empty() {
        return Err("has no triangles".into());
    }
    // Area-weighted centroid of the faces: the apex of every tetrahedron.
    let (mut area, mut centre) = (0.0, Vector3::zeros());
    for t in &mesh.triangles {
        let (a, b, c) = (v[t[0]], v[t[1]], v[t[2]]);
        let ar = (b - a).cross(&(c - a)).norm() / 2.0;
        area += ar;
        centre += ar * (a + b + c) / 3.0;
    }
    if area.is_nan() || area <= 0.0 {
        return Err("has faces of zero area only".into());
    }
    centre /= area;
    // MuJoCo's legacy mode: the centre of mass from tetrahedra on the face
    // centroid, then volume and inertia from tetrahedra on that centre.
    let com = centre + tetrahedra(&mesh.triangles, &v, centre).1;
    let (vol, _, second) = tetrahedra(&mesh.triangles, &v, com);
    if vol.is_nan() || vol <= 1e-300 {
        return Err("encloses no volume".into());
    }
    let inertia = Matrix3::identity() * second.trace() - second;
    Ok(MeshProps {
        volume: vol,
        com,
        inertia,
    })
}

/// Tetrahedra from `apex` over every triangle, each with the absolute value
/// of its volume: the volume, the centre relative to `apex` and `∫ r rᵀ dV`
/// about `apex`.
fn tetrahedra(
    triangles: &[[usize; 3]],
    v: &[Vector3<f64>],
    apex: Vector3<f64>,
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let (mut vol, mut first, mut second) = (0.0, Vector3::zeros(), Matrix3::zeros());
    for t in triangles {
        let (a, b, c) = (v[t[0]] - apex, v[t[1]] - apex, v[t[2]] - apex);
        let tv = (a.dot(&b.cross(&c)) / 6.0).abs();
        let sum = a + b + c;
        vol += tv;
        first += tv * sum / 4.0;
        second += tv / 20.0
            * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
    }
    let centre = if vol > 0.0 {
        first / vol
    } else {
        Vector3::zeros()
    };
    (vol, centre, second)
}

/// The solid primitives: volume and unit-density inertia about the centre
/// in the geom frame (z the axis), from MuJoCo's `size` convention
/// (radius, half-length, half-sizes). `None` for types without a volume.
pub(super) fn primitive(
    kind: mjcf_rs::body::GeomType,
    size: [f64; 3],
) -> Option<(f64, Matrix3<f64>)> {
    use mjcf_rs::body::GeomType as G;
    use std::f64::consts::PI;
    let diag = |x: f64, y: f64, z: f64| Matrix3::from_diagonal(&Vector3::new(x, y, z));
    Some(match kind {
        G::Sphere => {
            let r = size[0];
            let v = 4.0 / 3.0 * PI * r.powi(3);
            let i = 0.4 * v * r * r;
            (v, diag(i, i, i))
        }
        G::Capsule => {
            let (r, h) = (size[0], size[1]);
            let l = 2.0 * h;
            let v_cyl = PI * r * r * l;
            let v_caps = 4.0 / 3.0 * PI * r.powi(3);
            let v = v_cyl + v_caps;
            // Mass fractions at unit density are the volumes.
            let (mc, ms) = (v_cyl, v_caps);
            let ixx = mc * (3.0 * r * r + l * l) / 12.0
                + 0.4 * ms * r * r
                + ms * l * (3.0 * r + 2.0 * l) / 8.0;
            let izz = mc * r * r / 2.0 + 0.4 * ms * r * r;
            (v, diag(ixx, ixx, izz))
        }
        G::Cylinder => {
            let (r, h) = (size[0], size[1]);
            let l = 2.0 * h;
            let v = PI * r * r * l;
            let ixx = v * (3.0 * r * r + l * l) / 12.0;
            (v, diag(ixx, ixx, v * r * r / 2.0))
        }
        G::Ellipsoid => {
            let [a, b, c] = size;
            let v = 4.0 / 3.0 * PI * a * b * c;
            (
                v,
                diag(
                    v * (b * b + c * c) / 5.0,
                    v * (a * a + c * c) / 5.0,
                    v * (a * a + b * b) / 5.0,
                ),
            )
        }
        G::Box => {
            let [a, b, c] = size;
            let v = 8.0 * a * b * c;
            let (x, y, z) = (2.0 * a, 2.0 * b, 2.0 * c);
            (
                v,
                diag(
                    v * (y * y + z * z) / 12.0,
                    v * (x * x + z * z) / 12.0,
                    v * (x * x + y * y) / 12.0,
                ),
            )
        }
        G::Plane | G::Hfield | G::Sdf | G::Mesh => return None,
    })
}

/// A geom's mass properties in the body frame: `mass` kg, its centre at
/// `frame`'s origin offset by `com` (in the geom frame), `unit` the
/// unit-density inertia about the centre in the geom frame.
pub(super) fn placed(
    mass: f64,
    volume: f64,
    unit: &Matrix3<f64>,
    rotation: &Matrix3<f64>,
    centre: Vector3<f64>,
) -> Inertia {
    let scale = if volume > 0.0 { mass / volume } else { 0.0 };
    Inertia {
        mass,
        com: centre,
        inertia: rotation * (unit * scale) * rotation.transpose(),
    }
}

/// The rotation whose z axis is `dir` (the minimal rotation from +z, as
/// MuJoCo's `fromto` and `zaxis`).
pub(super) fn z_onto(dir: Vector3<f64>) -> Matrix3<f64> {
    let z = Vector3::z();
    let d = dir.normalize();
    let axis = z.cross(&d);
    let s = axis.norm();
    let c = z.dot(&d);
    if s < 1e-14 {
        return if c > 0.0 {
            Matrix3::identity()
        } else {
            Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))
        };
    }
    crate::joint::axis_angle(&(axis / s), s.atan2(c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn cube() -> TriMesh {
        let vertices = (0..8)
            .map(|i| {
                Vector3::new(
                    (i & 1) as f64 * 2.0 - 1.0,
                    ((i >> 1) & 1) as f64 * 2.0 - 1.0,
                    ((i >> 2) & 1) as f64 * 2.0 - 1.0,
                )
            })
            .collect();
        let q = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let triangles = q
            .iter()
            .flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]])
            .collect();
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// A mesh cube has the box's volume and inertia, and moves with its vertices.
    #[test]
    fn a_mesh_cube_is_the_box() {
        let p = mesh_props(&cube(), [0.1, 0.2, 0.3]).unwrap();
        let (v, i) = primitive(mjcf_rs::body::GeomType::Box, [0.1, 0.2, 0.3]).unwrap();
        assert_relative_eq!(p.volume, v, max_relative = 1e-12);
        assert_relative_eq!(p.inertia, i, max_relative = 1e-12, epsilon = 1e-15);
        assert_relative_eq!(p.com, Vector3::zeros(), epsilon = 1e-15);
    }

    #[test]
    fn z_onto_turns_z_onto_the_direction() {
        for d in [Vector3::new(1.0, 2.0, -3.0), Vector3::z(), -Vector3::z()] {
            let r = z_onto(d);
            assert_relative_eq!(r * Vector3::z(), d.normalize(), epsilon = 1e-14);
        }
    }
}
