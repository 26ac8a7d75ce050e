//! Linear interpolation from scattered surface points to the film grid.
//!
//! Data given on the bore surface (FE surface nodes, measured bore shapes)
//! come as points `(θ_deg, z_m)` that need not match the film grid. The
//! interpolation operator `I` (`N_film × N_points`) maps a point field `u`
//! to the film field
//!
//! ```text
//! u_film,k = Σ_p I_kp u_p,     Σ_p I_kp = 1,   I_kp ≥ 0,   ≤ 3 nonzeros per row,
//! ```
//!
//! and its transpose lumps film nodal quantities (forces) back onto the
//! points: `f_p = Σ_k I_kp f_film,k` (which conserves the total, since each
//! row of `I` sums to one).
//!
//! **Two dimensions.** The points are placed in the unrolled plane
//! `(x, y) = (θ, z/R)` — the plane `(R θ, z)` scaled by `1/R`, which leaves
//! barycentric weights unchanged — with `θ` taken modulo 360° and every point
//! copied at `θ − 2π` and `θ + 2π`, so that the seam `θ = 0 ≡ 2π` lies inside
//! the triangulation. A Delaunay triangulation of these points (`spade`) is
//! built once; a film node `P` inside triangle `(A, B, C)` gets the
//! barycentric weights
//!
//! ```text
//! w_B = ((P − A) × (C − A)) / D,   w_C = ((B − A) × (P − A)) / D,   w_A = 1 − w_B − w_C,
//! D = (B − A) × (C − A),
//! ```
//!
//! (one or two nonzeros when `P` lies on a vertex or an edge). The **cover**
//! of the points is the convex hull of the points and their copies. A film
//! node outside it by more than [`COVER_TOLERANCE`] times the bearing size
//! `max(2π R, L)` is an error; one within the tolerance takes the weights of
//! its projection onto the nearest hull edge. Points that leave a
//! circumferential gap (an FE model of one shell only) are caught by the
//! angular extent of the triangles: a film node in a triangle (or on an
//! edge) spanning [`MAX_GAP_DEG`] = 180° or more in θ lies outside the cover.
//! Smaller holes are interpolated linearly across. A node set all at one
//! angle is, through its periodic copies, uniform in `θ`.
//!
//! **One dimension.** When all points share one axial position (within the
//! tolerance) the data are taken as uniform in `z`, e.g. a measured
//! circumferential profile: linear interpolation in `θ` only, periodic over
//! 360°, between the two neighbouring points in angle (two nonzeros); two
//! points at one angle are then duplicates, and neighbours 180° or more
//! apart leave a gap (outside the cover) between them.

use bigend_kernel::grid::Grid;
use core::f64::consts::TAU;
use spade::{DelaunayTriangulation, HasPosition, Point2, PositionInTriangulation, Triangulation};

/// Angular extent (deg) of a triangle (or, at one z, an interval between
/// neighbouring points) from which the data count as leaving a circumferential
/// gap: a film node inside it lies outside the cover.
pub const MAX_GAP_DEG: f64 = 180.0;

/// Relative distance (to the bearing size `max(2π R, L)`) by which a film
/// node may lie outside the points' cover and still be interpolated.
pub const COVER_TOLERANCE: f64 = 1e-9;

/// A point on the bore surface: angle in degrees (any real value, taken
/// modulo 360°) and axial position in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Shell angle θ (deg), θ = 0 towards the small end.
    pub theta_deg: f64,
    /// Axial position z (m), `z ∈ [−L/2, L/2]`.
    pub z_m: f64,
}

/// Why an interpolation operator cannot be built. Point indices are
/// positions in the slice given to [`Interpolation::new`].
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MapError {
    /// A point coordinate is NaN or infinite.
    #[error("point {index} has a non-finite coordinate")]
    NonFinite {
        /// The offending point.
        index: usize,
    },
    /// Two points fall on the same place (θ modulo 360°).
    #[error("points {first} and {second} coincide (θ taken modulo 360°)")]
    Duplicate {
        /// The earlier point.
        first: usize,
        /// The later point.
        second: usize,
    },
    /// Too few points to interpolate from.
    #[error("{count} points are too few: at least {needed} are needed")]
    TooFewPoints {
        /// Points given.
        count: usize,
        /// Points needed (2 at one axial position, 3 otherwise).
        needed: usize,
    },
    /// The points cannot be triangulated (they span no triangle, or a
    /// coordinate is beyond the range the triangulation accepts, ~1e60).
    #[error("the points cannot be triangulated (no triangle, or a coordinate beyond ~1e60)")]
    Degenerate,
    /// A film node lies outside the points' cover.
    #[error("film node θ = {theta_deg:.1}°, z = {z_mm:.1} mm lies outside the cover of the points")]
    OutsideCover {
        /// The node's angle (deg).
        theta_deg: f64,
        /// The node's axial position (mm).
        z_mm: f64,
    },
    /// The bearing radius is not positive and finite.
    #[error("bearing radius {0} m is not positive and finite")]
    Radius(f64),
}

/// The linear interpolation operator `I` from scattered points to the film
/// grid: `N_film` rows (film node order `k = i Nz + j`) of at most three
/// `(point, weight)` pairs; unused slots carry weight 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Interpolation {
    n_points: usize,
    columns: Vec<[usize; 3]>,
    weights: Vec<[f64; 3]>,
}

/// A film node's coordinates in the unrolled dimensionless plane `(θ, z/R)`.
type Plane = [f64; 2];

/// A triangulation vertex: a position in the plane and its point's index.
#[derive(Debug, Clone, Copy)]
struct Vertex {
    at: Plane,
    point: usize,
}

impl HasPosition for Vertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        Point2::new(self.at[0], self.at[1])
    }
}

/// One row of `I`.
type Row = ([usize; 3], [f64; 3]);

impl Interpolation {
    /// Builds `I` for the film grid `grid` of a bearing of radius `radius_m`
    /// from the points `points` (module docs: Delaunay barycentric, or
    /// periodic linear in θ when all points share one z).
    ///
    /// # Errors
    /// [`MapError`]: a non-finite or duplicate point, too few points, a
    /// degenerate set, a film node outside the cover, a bad radius.
    pub fn new(points: &[SurfacePoint], grid: &Grid<f64>, radius_m: f64) -> Result<Self, MapError> {
        if !(radius_m > 0.0 && radius_m.is_finite()) {
            return Err(MapError::Radius(radius_m));
        }
        let plane = to_plane(points, radius_m)?;
        check_duplicates(&plane)?;
        let tolerance = COVER_TOLERANCE * TAU.max(2.0 * grid.half_width());
        let nodes = film_nodes(grid);
        let (z_min, z_max) = plane
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[1]), hi.max(p[1]))
            });
        let rows = if z_max - z_min <= tolerance {
            rows_along_theta(&plane, &nodes, radius_m)?
        } else {
            rows_on_triangulation(&plane, &nodes, tolerance, radius_m)?
        };
        let (columns, weights) = rows.into_iter().unzip();
        Ok(Self {
            n_points: points.len(),
            columns,
            weights,
        })
    }

    /// Number of film nodes (rows of `I`).
    pub fn n_film(&self) -> usize {
        self.columns.len()
    }

    /// Number of points (columns of `I`).
    pub fn n_points(&self) -> usize {
        self.n_points
    }

    /// The nonzeros `(point, weight)` of row `k` (film node `k`).
    ///
    /// # Panics
    /// If `k ≥ n_film()`.
    pub fn row(&self, k: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.columns[k]
            .iter()
            .zip(self.weights[k])
            .filter(|(_, w)| *w != 0.0)
            .map(|(&c, w)| (c, w))
    }

    /// The film field `I u` of the point field `u` (length `n_points()`).
    ///
    /// # Panics
    /// If `point_field.len() != n_points()`.
    pub fn apply(&self, point_field: &[f64]) -> Vec<f64> {
        assert_eq!(point_field.len(), self.n_points, "point field length");
        (0..self.n_film())
            .map(|k| self.row(k).map(|(c, w)| w * point_field[c]).sum())
            .collect()
    }

    /// The point field `Iᵀ f` of the film field `f` (length `n_film()`):
    /// nodal forces lumped onto the points.
    ///
    /// # Panics
    /// If `film_field.len() != n_film()`.
    pub fn apply_transpose(&self, film_field: &[f64]) -> Vec<f64> {
        assert_eq!(film_field.len(), self.n_film(), "film field length");
        let mut out = vec![0.0; self.n_points];
        for (k, &f) in film_field.iter().enumerate() {
            for (c, w) in self.row(k) {
                out[c] += w * f;
            }
        }
        out
    }
}

/// The points in the plane `(θ ∈ [0, 2π), z/R)`.
fn to_plane(points: &[SurfacePoint], radius_m: f64) -> Result<Vec<Plane>, MapError> {
    points
        .iter()
        .enumerate()
        .map(|(index, p)| {
            if !(p.theta_deg.is_finite() && p.z_m.is_finite()) {
                return Err(MapError::NonFinite { index });
            }
            let theta = p.theta_deg.rem_euclid(360.0).to_radians();
            // The triangulation rejects nonzero magnitudes below ~1.8e-43: flush them.
            let flush = |v: f64| {
                if v.abs() < spade::MIN_ALLOWED_VALUE {
                    0.0
                } else {
                    v
                }
            };
            Ok([
                flush(if theta < TAU { theta } else { 0.0 }),
                flush(p.z_m / radius_m),
            ])
        })
        .collect()
}

/// Rejects two points at the same place.
fn check_duplicates(plane: &[Plane]) -> Result<(), MapError> {
    let mut order: Vec<usize> = (0..plane.len()).collect();
    order.sort_by(|&a, &b| {
        plane[a]
            .partial_cmp(&plane[b])
            .unwrap_or(core::cmp::Ordering::Equal)
    });
    match order.windows(2).find(|w| plane[w[0]] == plane[w[1]]) {
        Some(w) => Err(MapError::Duplicate {
            first: w[0].min(w[1]),
            second: w[0].max(w[1]),
        }),
        None => Ok(()),
    }
}

/// The film nodes in the plane, in film order.
fn film_nodes(grid: &Grid<f64>) -> Vec<Plane> {
    (0..grid.n_theta())
        .flat_map(|i| (0..grid.n_z()).map(move |j| [grid.theta(i), grid.zeta(j)]))
        .collect()
}

/// Rows of periodic linear interpolation in θ (all points at one z).
fn rows_along_theta(plane: &[Plane], nodes: &[Plane], radius_m: f64) -> Result<Vec<Row>, MapError> {
    if plane.len() < 2 {
        return Err(MapError::TooFewPoints {
            count: plane.len(),
            needed: 2,
        });
    }
    let mut order: Vec<usize> = (0..plane.len()).collect();
    order.sort_by(|&a, &b| plane[a][0].total_cmp(&plane[b][0]));
    let angles: Vec<f64> = order.iter().map(|&p| plane[p][0]).collect();
    // Uniform in z: two points at one angle are at the same place.
    if let Some(k) = angles.windows(2).position(|w| w[0] == w[1]) {
        let (a, b) = (order[k], order[k + 1]);
        return Err(MapError::Duplicate {
            first: a.min(b),
            second: a.max(b),
        });
    }
    nodes
        .iter()
        .map(|node| {
            // First point at or after the node's angle (periodically).
            let hi = angles.partition_point(|&a| a < node[0]);
            let lo = if hi == 0 { angles.len() - 1 } else { hi - 1 };
            let hi = hi % angles.len();
            let span = (angles[hi] - angles[lo]).rem_euclid(TAU);
            let t = (node[0] - angles[lo]).rem_euclid(TAU) / span;
            if span < MAX_GAP_DEG.to_radians() || t == 0.0 {
                Ok(([order[lo], order[hi], 0], [1.0 - t, t, 0.0]))
            } else {
                Err(outside(*node, radius_m))
            }
        })
        .collect()
}

/// Rows of barycentric interpolation on the Delaunay triangulation of the
/// points and their copies at `θ ± 2π`.
fn rows_on_triangulation(
    plane: &[Plane],
    nodes: &[Plane],
    tolerance: f64,
    radius_m: f64,
) -> Result<Vec<Row>, MapError> {
    if plane.len() < 3 {
        return Err(MapError::TooFewPoints {
            count: plane.len(),
            needed: 3,
        });
    }
    let vertices = [-TAU, 0.0, TAU]
        .iter()
        .flat_map(|&shift| {
            plane.iter().enumerate().map(move |(point, p)| Vertex {
                at: [p[0] + shift, p[1]],
                point,
            })
        })
        .collect();
    let triangulation: DelaunayTriangulation<Vertex> =
        DelaunayTriangulation::bulk_load(vertices).map_err(|_| MapError::Degenerate)?;
    nodes
        .iter()
        .map(|node| locate(&triangulation, *node, tolerance, radius_m))
        .collect()
}

/// The row of the film node `node`.
fn locate(
    triangulation: &DelaunayTriangulation<Vertex>,
    node: Plane,
    tolerance: f64,
    radius_m: f64,
) -> Result<Row, MapError> {
    let (row, extent) = match triangulation.locate(Point2::new(node[0], node[1])) {
        PositionInTriangulation::OnVertex(v) => {
            let point = triangulation.vertex(v).data().point;
            (([point, 0, 0], [1.0, 0.0, 0.0]), 0.0)
        }
        PositionInTriangulation::OnEdge(e) => {
            let [a, b] = triangulation.directed_edge(e).vertices().map(|v| *v.data());
            (edge_row(a, b, node).0, theta_extent(&[a, b]))
        }
        PositionInTriangulation::OnFace(f) => {
            let [a, b, c] = triangulation.face(f).vertices().map(|v| *v.data());
            (barycentric_row(a, b, c, node), theta_extent(&[a, b, c]))
        }
        PositionInTriangulation::OutsideOfConvexHull(_) => {
            let (row, distance, extent) = triangulation
                .convex_hull()
                .map(|e| {
                    let [a, b] = e.vertices().map(|v| *v.data());
                    let (row, distance) = edge_row(a, b, node);
                    (row, distance, theta_extent(&[a, b]))
                })
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .ok_or(MapError::Degenerate)?;
            if distance > tolerance {
                return Err(outside(node, radius_m));
            }
            (row, extent)
        }
        PositionInTriangulation::NoTriangulation => return Err(MapError::Degenerate),
    };
    if extent < MAX_GAP_DEG.to_radians() {
        Ok(row)
    } else {
        Err(outside(node, radius_m))
    }
}

/// The error of the film node `node` outside the cover.
fn outside(node: Plane, radius_m: f64) -> MapError {
    MapError::OutsideCover {
        theta_deg: node[0].to_degrees(),
        z_mm: node[1] * radius_m * 1e3,
    }
}

/// The angular extent (rad) of a triangle or an edge in the unrolled plane.
fn theta_extent(vertices: &[Vertex]) -> f64 {
    let (lo, hi) = vertices
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.at[0]), hi.max(v.at[0]))
        });
    hi - lo
}

/// Barycentric weights of `p` in triangle `(a, b, c)`.
fn barycentric_row(a: Vertex, b: Vertex, c: Vertex, p: Plane) -> Row {
    let cross = |u: Plane, v: Plane| u[0] * v[1] - u[1] * v[0];
    let sub = |u: Plane, v: Plane| [u[0] - v[0], u[1] - v[1]];
    let (ab, ac, ap) = (sub(b.at, a.at), sub(c.at, a.at), sub(p, a.at));
    let d = cross(ab, ac);
    let w_b = cross(ap, ac) / d;
    let w_c = cross(ab, ap) / d;
    ([a.point, b.point, c.point], [1.0 - w_b - w_c, w_b, w_c])
}

/// Linear weights of the projection of `p` onto segment `(a, b)` (clamped
/// to the segment) and the distance from `p` to it.
fn edge_row(a: Vertex, b: Vertex, p: Plane) -> (Row, f64) {
    let (dx, dy) = (b.at[0] - a.at[0], b.at[1] - a.at[1]);
    let length2 = dx * dx + dy * dy;
    let t = if length2 > 0.0 {
        (((p[0] - a.at[0]) * dx + (p[1] - a.at[1]) * dy) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qy) = (a.at[0] + t * dx, a.at[1] + t * dy);
    let distance = (p[0] - qx).hypot(p[1] - qy);
    (([a.point, b.point, 0], [1.0 - t, t, 0.0]), distance)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bigend_kernel::grid::AxialBoundary;

    const R: f64 = 0.025;
    const L: f64 = 0.02;

    fn grid() -> Grid<f64> {
        Grid::new(24, 5, L / R, AxialBoundary::Ambient).unwrap()
    }

    /// A scattered cover: a jittered 17 × 4 set of points plus the two edges.
    fn scattered() -> Vec<SurfacePoint> {
        let mut points = Vec::new();
        for i in 0..17 {
            for j in 0..4 {
                let jitter = ((i * 7 + j * 3) % 5) as f64 * 0.1;
                points.push(SurfacePoint {
                    theta_deg: (i as f64 + jitter) * 360.0 / 17.0,
                    z_m: -L / 2.0 + (j as f64 + 0.5 + 0.2 * jitter) * L / 4.2,
                });
            }
        }
        for i in 0..13 {
            for z in [-L / 2.0, L / 2.0] {
                points.push(SurfacePoint {
                    theta_deg: 5.0 + i as f64 * 360.0 / 13.0,
                    z_m: z,
                });
            }
        }
        points
    }

    /// Linear interpolation reproduces a field linear in z exactly; every
    /// row sums to one and has at most three nonzeros.
    #[test]
    fn reproduces_fields_linear_in_z_and_constants() {
        let points = scattered();
        let map = Interpolation::new(&points, &grid(), R).unwrap();
        let field: Vec<f64> = points.iter().map(|p| 3.0 + 40.0 * p.z_m).collect();
        let film = map.apply(&field);
        let g = grid();
        for i in 0..g.n_theta() {
            for j in 0..g.n_z() {
                let z = g.zeta(j) * R;
                assert!((film[g.index(i, j)] - (3.0 + 40.0 * z)).abs() < 1e-12);
            }
        }
        for k in 0..map.n_film() {
            let sum: f64 = map.row(k).map(|(_, w)| w).sum();
            assert!((sum - 1.0).abs() < 1e-12);
            assert!(map.row(k).count() <= 3);
        }
    }

    #[test]
    fn transpose_is_the_adjoint_and_conserves_totals() {
        let points = scattered();
        let map = Interpolation::new(&points, &grid(), R).unwrap();
        let u: Vec<f64> = (0..points.len()).map(|p| (p as f64 * 0.37).sin()).collect();
        let f: Vec<f64> = (0..map.n_film()).map(|k| (k as f64 * 0.11).cos()).collect();
        let iu = map.apply(&u);
        let itf = map.apply_transpose(&f);
        let lhs: f64 = iu.iter().zip(&f).map(|(a, b)| a * b).sum();
        let rhs: f64 = u.iter().zip(&itf).map(|(a, b)| a * b).sum();
        assert!((lhs - rhs).abs() < 1e-12 * lhs.abs().max(1.0));
        let total: f64 = f.iter().sum();
        assert!((itf.iter().sum::<f64>() - total).abs() < 1e-12);
    }

    #[test]
    fn seam_is_periodic() {
        // Points at 10°, 100°, ..., 340°: film θ = 0 lies between 340° and 370°.
        let points: Vec<SurfacePoint> = (0..4)
            .flat_map(|i| {
                [-L / 2.0, L / 2.0].map(|z| SurfacePoint {
                    theta_deg: 10.0 + 110.0 * i as f64,
                    z_m: z,
                })
            })
            .collect();
        let map = Interpolation::new(&points, &grid(), R).unwrap();
        // Value 1 at 340°, 0 elsewhere: at θ = 0, 20/30 of the way from 340° to 10°.
        let field: Vec<f64> = points
            .iter()
            .map(|p| f64::from(p.theta_deg == 340.0))
            .collect();
        let film = map.apply(&field);
        assert!((film[0] - 1.0 / 3.0).abs() < 1e-12, "{}", film[0]);
    }

    #[test]
    fn node_outside_the_cover_is_named() {
        let points: Vec<SurfacePoint> = scattered()
            .into_iter()
            .filter(|p| p.z_m < L / 2.0)
            .collect();
        let err = Interpolation::new(&points, &grid(), R).unwrap_err();
        assert!(
            matches!(err, MapError::OutsideCover { z_mm, .. } if (z_mm - 10.0).abs() < 1e-9),
            "{err}"
        );
        assert_eq!(
            err.to_string(),
            "film node θ = 0.0°, z = 10.0 mm lies outside the cover of the points"
        );
    }

    #[test]
    fn nodes_within_the_tolerance_of_the_cover_are_projected() {
        // Points end 1e-11 m inside the edges (tolerance: 1e-9 · 2π R ≈ 1.6e-10 m).
        let inset = 1e-11;
        let points: Vec<SurfacePoint> = (0..8)
            .flat_map(|i| {
                [-L / 2.0 + inset, L / 2.0 - inset].map(|z| SurfacePoint {
                    theta_deg: 45.0 * i as f64,
                    z_m: z,
                })
            })
            .collect();
        let map = Interpolation::new(&points, &grid(), R).unwrap();
        let field: Vec<f64> = points.iter().map(|p| f64::from(p.z_m > 0.0)).collect();
        let film = map.apply(&field);
        let g = grid();
        for i in 0..g.n_theta() {
            assert_eq!(film[g.index(i, 0)], 0.0);
            assert_eq!(film[g.index(i, g.n_z() - 1)], 1.0);
        }
    }

    #[test]
    fn a_circumferential_gap_is_outside_the_cover() {
        // The rod shell only (−90°…90°), on the two edges.
        let shell: Vec<SurfacePoint> = (0..5)
            .flat_map(|i| {
                [-L / 2.0, L / 2.0].map(|z| SurfacePoint {
                    theta_deg: -90.0 + 45.0 * i as f64,
                    z_m: z,
                })
            })
            .collect();
        assert_eq!(
            Interpolation::new(&shell, &grid(), R)
                .unwrap_err()
                .to_string(),
            "film node θ = 105.0°, z = -10.0 mm lies outside the cover of the points"
        );
        let ring: Vec<SurfacePoint> = [0.0, 90.0, 270.0]
            .map(|t| SurfacePoint {
                theta_deg: t,
                z_m: 0.0,
            })
            .to_vec();
        assert_eq!(
            Interpolation::new(&ring, &grid(), R)
                .unwrap_err()
                .to_string(),
            "film node θ = 105.0°, z = -10.0 mm lies outside the cover of the points"
        );
    }

    #[test]
    fn one_axial_position_means_uniform_in_z() {
        let points: Vec<SurfacePoint> = (0..6)
            .map(|i| SurfacePoint {
                theta_deg: 60.0 * i as f64 + 30.0,
                z_m: 0.0,
            })
            .collect();
        let map = Interpolation::new(&points, &grid(), R).unwrap();
        let field: Vec<f64> = (0..6).map(|i| i as f64).collect();
        let film = map.apply(&field);
        let g = grid();
        // θ = 0 is halfway between 330° (value 5) and 30° (value 0).
        for j in 0..g.n_z() {
            assert!((film[g.index(0, j)] - 2.5).abs() < 1e-12);
            // θ = 45° (i = 3): a quarter of the way from 30° to 90°.
            assert!((film[g.index(3, j)] - 0.25).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_point_sets_are_rejected() {
        let g = grid();
        let p = |t: f64, z: f64| SurfacePoint {
            theta_deg: t,
            z_m: z,
        };
        assert_eq!(
            Interpolation::new(&[p(0.0, 0.0), p(f64::NAN, 0.0)], &g, R),
            Err(MapError::NonFinite { index: 1 })
        );
        assert_eq!(
            Interpolation::new(&[p(0.0, 0.0), p(10.0, 0.0), p(360.0, 0.0)], &g, R),
            Err(MapError::Duplicate {
                first: 0,
                second: 2
            })
        );
        assert_eq!(
            Interpolation::new(&[p(0.0, 0.0), p(90.0, 0.0), p(0.0, 1e-15)], &g, R),
            Err(MapError::Duplicate {
                first: 0,
                second: 2
            })
        );
        assert_eq!(
            Interpolation::new(&[p(0.0, 0.0)], &g, R),
            Err(MapError::TooFewPoints {
                count: 1,
                needed: 2
            })
        );
        assert_eq!(
            Interpolation::new(&[p(0.0, -L), p(10.0, L)], &g, R),
            Err(MapError::TooFewPoints {
                count: 2,
                needed: 3
            })
        );
        assert_eq!(
            Interpolation::new(&[p(0.0, 0.0), p(1.0, 0.0)], &g, -1.0),
            Err(MapError::Radius(-1.0))
        );
        assert_eq!(
            Interpolation::new(&[p(0.0, -L), p(120.0, L), p(240.0, 1e70)], &g, R),
            Err(MapError::Degenerate)
        );
        // Magnitudes below the triangulation's range are flushed to zero.
        let tiny = [
            p(1e-60, -L),
            p(120.0, -L),
            p(240.0, -L),
            p(0.0, L),
            p(120.0, L),
            p(240.0, L),
            p(60.0, 1e-300),
        ];
        assert!(Interpolation::new(&tiny, &g, R).is_ok());
    }
}
