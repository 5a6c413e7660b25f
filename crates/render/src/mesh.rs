//! Unit meshes (centred on the origin, extent 1 along each axis): a cube and a z-axis
//! cylinder, as interleaved position and normal (6 floats per vertex) with u16 indices.

use core::f32::consts::TAU;

/// Segments around the cylinder.
pub const CYLINDER_SEGMENTS: u16 = 32;

/// Vertices (x, y, z, nx, ny, nz) and counter-clockwise triangles.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    /// Interleaved position and normal.
    pub vertices: Vec<f32>,
    /// Triangle list.
    pub indices: Vec<u16>,
}

impl Mesh {
    fn vertex(&mut self, p: [f32; 3], n: [f32; 3]) -> u16 {
        let index = (self.vertices.len() / 6) as u16;
        self.vertices.extend_from_slice(&p);
        self.vertices.extend_from_slice(&n);
        index
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.vertices.len() / 6
    }
}

/// The unit cube: 24 vertices (flat normals), 12 triangles.
pub fn cube() -> Mesh {
    let mut m = Mesh::default();
    // For each face: normal, and two in-face axes u, v with u x v = normal.
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
    ];
    for (n, u, v) in faces {
        let corner = |su: f32, sv: f32| {
            [
                0.5 * n[0] + 0.5 * su * u[0] + 0.5 * sv * v[0],
                0.5 * n[1] + 0.5 * su * u[1] + 0.5 * sv * v[1],
                0.5 * n[2] + 0.5 * su * u[2] + 0.5 * sv * v[2],
            ]
        };
        let a = m.vertex(corner(-1.0, -1.0), n);
        let b = m.vertex(corner(1.0, -1.0), n);
        let c = m.vertex(corner(1.0, 1.0), n);
        let d = m.vertex(corner(-1.0, 1.0), n);
        m.indices.extend_from_slice(&[a, b, c, a, c, d]);
    }
    m
}

/// The unit cylinder along z (diameter 1, length 1): smooth sides, flat caps.
pub fn cylinder() -> Mesh {
    let mut m = Mesh::default();
    let n = CYLINDER_SEGMENTS;
    let ring = |i: u16| {
        let a = TAU * f32::from(i) / f32::from(n);
        (a.cos(), a.sin())
    };
    let side0 = m.vertex_count() as u16;
    for i in 0..n {
        let (c, s) = ring(i);
        m.vertex([0.5 * c, 0.5 * s, -0.5], [c, s, 0.0]);
        m.vertex([0.5 * c, 0.5 * s, 0.5], [c, s, 0.0]);
    }
    for i in 0..n {
        let j = (i + 1) % n;
        let (b0, t0, b1, t1) = (
            side0 + 2 * i,
            side0 + 2 * i + 1,
            side0 + 2 * j,
            side0 + 2 * j + 1,
        );
        m.indices.extend_from_slice(&[b0, b1, t1, b0, t1, t0]);
    }
    for (z, nz) in [(0.5f32, 1.0f32), (-0.5, -1.0)] {
        let centre = m.vertex([0.0, 0.0, z], [0.0, 0.0, nz]);
        let first = m.vertex_count() as u16;
        for i in 0..n {
            let (c, s) = ring(i);
            m.vertex([0.5 * c, 0.5 * s, z], [0.0, 0.0, nz]);
        }
        for i in 0..n {
            let (a, b) = (first + i, first + (i + 1) % n);
            if nz > 0.0 {
                m.indices.extend_from_slice(&[centre, a, b]);
            } else {
                m.indices.extend_from_slice(&[centre, b, a]);
            }
        }
    }
    m
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// Every triangle winds counter-clockwise seen from outside: its normal points away from
    /// the centre.
    fn assert_outward(m: &Mesh) {
        for t in m.indices.chunks(3) {
            let p = |i: u16| {
                let k = usize::from(i) * 6;
                nalgebra::Vector3::new(m.vertices[k], m.vertices[k + 1], m.vertices[k + 2])
            };
            let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
            let normal = (b - a).cross(&(c - a));
            let centroid = (a + b + c) / 3.0;
            assert!(normal.dot(&centroid) > 0.0, "inward triangle {t:?}");
        }
    }

    #[test]
    fn cube_and_cylinder_triangles_face_outwards() {
        assert_outward(&cube());
        assert_outward(&cylinder());
    }

    #[test]
    fn meshes_span_the_unit_extent() {
        for m in [cube(), cylinder()] {
            for axis in 0..3 {
                let values = m.vertices.chunks(6).map(|v| v[axis]);
                let max = values.clone().fold(f32::MIN, f32::max);
                let min = values.fold(f32::MAX, f32::min);
                assert!((max - 0.5).abs() < 1e-6 && (min + 0.5).abs() < 1e-6);
            }
        }
    }
}
