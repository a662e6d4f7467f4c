//! Signed distance from a point to a closed, outward-oriented triangle mesh: the nearest
//! triangle found through a bounding-volume tree, the sign from the angle-weighted
//! pseudonormal of the nearest feature (Bærentzen & Aanæs 2005: for a closed manifold mesh,
//! `(p − c)·n` has the sign of the distance, whatever feature `c` lies on). Negative inside.

use std::collections::HashMap;

use handsim_mesh::TriangleMesh;

use super::closest_point_on_triangle::{
    add, closest_point_on_triangle, cross, dot, scale, sub, unit, Feature,
};

/// Triangles per leaf of the tree.
const LEAF_SIZE: usize = 4;

/// An axis-aligned box `(min, max)`, m.
#[derive(Clone, Copy, Debug)]
struct Aabb {
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        lo: [f64::INFINITY; 3],
        hi: [f64::NEG_INFINITY; 3],
    };
    fn grow(&mut self, p: [f64; 3]) {
        for (k, &x) in p.iter().enumerate() {
            self.lo[k] = self.lo[k].min(x);
            self.hi[k] = self.hi[k].max(x);
        }
    }
    /// Squared distance from `p` to the box (0 inside).
    fn distance_squared(&self, p: [f64; 3]) -> f64 {
        (0..3)
            .map(|k| {
                let d = (self.lo[k] - p[k]).max(p[k] - self.hi[k]).max(0.0);
                d * d
            })
            .sum()
    }
}

/// A node of the tree: a box and either two children or a range of `order`.
#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Children (`left`, `left + 1`... stored as indices) or, for a leaf, `usize::MAX`.
    left: usize,
    right: usize,
    /// Leaf: `order[start..end]`.
    start: usize,
    end: usize,
}

/// A closed triangle mesh prepared for signed-distance queries (in its own frame, m).
#[derive(Clone, Debug)]
pub struct MeshSignedDistance {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[usize; 3]>,
    face_normals: Vec<[f64; 3]>,
    vertex_normals: Vec<[f64; 3]>,
    /// Pseudonormal of each triangle's edges (0,1), (0,2), (1,2).
    edge_normals: Vec<[[f64; 3]; 3]>,
    nodes: Vec<Node>,
    order: Vec<usize>,
    bounds: Aabb,
}

impl MeshSignedDistance {
    /// Prepares `mesh` (closed, triangles counter-clockwise about the outward normal, as
    /// `handsim_mesh::load_contact_mesh` gives them).
    pub fn new(mesh: &TriangleMesh) -> MeshSignedDistance {
        let v = &mesh.vertices;
        let t = &mesh.triangles;
        let face_normals: Vec<[f64; 3]> = t
            .iter()
            .map(|&[a, b, c]| unit(cross(sub(v[b], v[a]), sub(v[c], v[a]))))
            .collect();
        // Vertex pseudonormals: face normals weighted by the face's angle at the vertex.
        let mut vertex_normals = vec![[0.0; 3]; v.len()];
        for (f, tri) in t.iter().enumerate() {
            for k in 0..3 {
                let p = v[tri[k]];
                let e1 = unit(sub(v[tri[(k + 1) % 3]], p));
                let e2 = unit(sub(v[tri[(k + 2) % 3]], p));
                let angle = dot(e1, e2).clamp(-1.0, 1.0).acos();
                vertex_normals[tri[k]] = add(vertex_normals[tri[k]], scale(face_normals[f], angle));
            }
        }
        // Edge pseudonormals: the sum of the two faces' normals.
        let mut edge_sum: HashMap<(usize, usize), [f64; 3]> = HashMap::new();
        for (f, tri) in t.iter().enumerate() {
            for (i, j) in [(0, 1), (0, 2), (1, 2)] {
                let key = (tri[i].min(tri[j]), tri[i].max(tri[j]));
                let e = edge_sum.entry(key).or_insert([0.0; 3]);
                *e = add(*e, face_normals[f]);
            }
        }
        let edge_normals = t
            .iter()
            .map(|tri| {
                [(0, 1), (0, 2), (1, 2)]
                    .map(|(i, j)| edge_sum[&(tri[i].min(tri[j]), tri[i].max(tri[j]))])
            })
            .collect();
        let centroids: Vec<[f64; 3]> = t
            .iter()
            .map(|&[a, b, c]| scale(add(add(v[a], v[b]), v[c]), 1.0 / 3.0))
            .collect();
        let mut order: Vec<usize> = (0..t.len()).collect();
        let mut nodes = Vec::new();
        let mut bounds = Aabb::EMPTY;
        for p in v {
            bounds.grow(*p);
        }
        if !t.is_empty() {
            build(v, t, &centroids, &mut order, 0, t.len(), &mut nodes);
        }
        MeshSignedDistance {
            vertices: v.clone(),
            triangles: t.clone(),
            face_normals,
            vertex_normals,
            edge_normals,
            nodes,
            order,
            bounds,
        }
    }

    /// The mesh's vertices (m, its frame).
    pub fn vertices(&self) -> &[[f64; 3]] {
        &self.vertices
    }

    /// The centroid of every triangle (m, its frame): where Simbody's elastic foundation puts
    /// its springs.
    pub fn face_centroids(&self) -> Vec<[f64; 3]> {
        self.triangles
            .iter()
            .map(|&[a, b, c]| {
                let v = &self.vertices;
                scale(add(add(v[a], v[b]), v[c]), 1.0 / 3.0)
            })
            .collect()
    }

    /// Squared distance from `p` to the mesh's bounding box (0 inside it).
    pub fn box_distance_squared(&self, p: [f64; 3]) -> f64 {
        self.bounds.distance_squared(p)
    }

    /// Signed distance from `p` (its frame, m) to the surface: negative inside. `NaN` for a
    /// mesh without triangles.
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        if self.nodes.is_empty() {
            return f64::NAN;
        }
        let mut best = f64::INFINITY;
        let mut best_hit = (0usize, [0.0; 3], Feature::Face);
        let mut stack = vec![0usize];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n];
            if node.bounds.distance_squared(p) >= best {
                continue;
            }
            if node.left == usize::MAX {
                for &f in &self.order[node.start..node.end] {
                    let [a, b, c] = self.triangles[f];
                    let (q, feature) = closest_point_on_triangle(
                        p,
                        self.vertices[a],
                        self.vertices[b],
                        self.vertices[c],
                    );
                    let d = sub(p, q);
                    let d2 = dot(d, d);
                    if d2 < best {
                        best = d2;
                        best_hit = (f, q, feature);
                    }
                }
            } else {
                // Visit the nearer child first (pushed last).
                let (l, r) = (node.left, node.right);
                let dl = self.nodes[l].bounds.distance_squared(p);
                let dr = self.nodes[r].bounds.distance_squared(p);
                if dl < dr {
                    stack.push(r);
                    stack.push(l);
                } else {
                    stack.push(l);
                    stack.push(r);
                }
            }
        }
        let (f, q, feature) = best_hit;
        let normal = match feature {
            Feature::Face => self.face_normals[f],
            Feature::Vertex(k) => self.vertex_normals[self.triangles[f][k]],
            Feature::Edge(0, 1) => self.edge_normals[f][0],
            Feature::Edge(0, 2) => self.edge_normals[f][1],
            Feature::Edge(_, _) => self.edge_normals[f][2],
        };
        let distance = best.sqrt();
        if dot(sub(p, q), normal) < 0.0 {
            -distance
        } else {
            distance
        }
    }
}

/// Builds the subtree over `order[start..end]` (median split on the longest axis of the
/// centroids' box); returns its node index.
fn build(
    v: &[[f64; 3]],
    t: &[[usize; 3]],
    centroids: &[[f64; 3]],
    order: &mut [usize],
    start: usize,
    end: usize,
    nodes: &mut Vec<Node>,
) -> usize {
    let mut bounds = Aabb::EMPTY;
    let mut cbox = Aabb::EMPTY;
    for &f in &order[start..end] {
        for &i in &t[f] {
            bounds.grow(v[i]);
        }
        cbox.grow(centroids[f]);
    }
    let index = nodes.len();
    nodes.push(Node {
        bounds,
        left: usize::MAX,
        right: usize::MAX,
        start,
        end,
    });
    if end - start <= LEAF_SIZE {
        return index;
    }
    let extent: Vec<f64> = (0..3).map(|k| cbox.hi[k] - cbox.lo[k]).collect();
    let axis = (0..3)
        .max_by(|&a, &b| extent[a].total_cmp(&extent[b]))
        .unwrap_or(0);
    let mid = start + (end - start) / 2;
    order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
        centroids[a][axis]
            .total_cmp(&centroids[b][axis])
            .then(a.cmp(&b))
    });
    let left = build(v, t, centroids, order, start, mid, nodes);
    let right = build(v, t, centroids, order, mid, end, nodes);
    nodes[index].left = left;
    nodes[index].right = right;
    index
}

#[cfg(test)]
mod tests {
    use super::super::closest_point_on_triangle::norm;
    use super::*;
    use handsim_mesh::{Axis, Cylinder, Icosphere};

    #[test]
    fn sphere_mesh_distances_match_the_sphere_to_its_chord_error() {
        let r = 0.01;
        let mesh = Icosphere { radius: r }.mesh(0.001).expect("mesh");
        let sd = MeshSignedDistance::new(&mesh);
        // Flat faces inside the sphere: a face of circumradius ρ ≈ 1.25 e/√3 (edges up to
        // 1.25 × the 1 mm target) lies ρ²/2r ≈ 0.026 mm inside a 10 mm sphere.
        for p in [
            [0.0, 0.0, 0.0],
            [0.005, 0.0, 0.0],
            [0.0, 0.02, 0.0],
            [0.01, 0.01, 0.01],
            [-0.003, 0.004, -0.0095],
        ] {
            let exact = norm(p) - r;
            let got = sd.signed_distance(p);
            assert!((got - exact).abs() < 3e-5, "{p:?}: {got} vs {exact}");
        }
    }

    #[test]
    fn cylinder_mesh_is_negative_inside_positive_outside_near_edges() {
        let mesh = Cylinder {
            radius: 0.01,
            length: 0.04,
            axis: Axis::Z,
        }
        .mesh(0.002)
        .expect("mesh");
        let sd = MeshSignedDistance::new(&mesh);
        // Just inside and outside the rim (edge and vertex features).
        assert!(sd.signed_distance([0.0099, 0.0, 0.0199]) < 0.0);
        assert!(sd.signed_distance([0.0101, 0.0, 0.0201]) > 0.0);
        // Cap: 1 mm above.
        assert!((sd.signed_distance([0.0, 0.0, 0.021]) - 0.001).abs() < 1e-12);
        // Axis: 10 mm from the side, minus chord sag.
        let d = sd.signed_distance([0.0, 0.0, 0.0]);
        assert!((-0.01..-0.0098).contains(&d), "{d}");
    }
}
