//! Flooded supply regions: Dirichlet nodes with `p = p_supply`, `θ_f = 1`.
//!
//! * An **axial groove line** at angle `θ_g` floods the whole node column
//!   nearest to `θ_g` (all interior axial rows).
//! * A **circular hole** of diameter `d` centred at `(θ_h, z_h)` floods every
//!   node within `d/2` of its centre on the unwrapped surface
//!   (`(R Δθ)² + (z − z_h)² ≤ (d/2)²`), and always the node nearest to its
//!   centre, so a hole smaller than the grid spacing still feeds the film.
//!
//! With [`AxialBoundary::Ambient`] the edge rows are Dirichlet at ambient
//! pressure and take precedence over a supply region that reaches them (a
//! groove ends at the bearing edge; the corner node is the edge's).
//!
//! Regions live in a fixed-capacity [`Supplies`] list; the per-node lookup
//! [`node_condition`] scans it, so no mask storage is needed, and a sweep
//! over every node ([`for_each_node_condition`], the node mask of a film
//! setup) looks each region's nearest node up once.

use crate::error::{InputField, KernelError};
use crate::grid::{AxialBoundary, Grid, wrap_angle};
use crate::scalar::Real;

/// Capacity of a [`Supplies`] list.
pub const MAX_SUPPLIES: usize = 8;

/// Shape and place of a supply region, in dimensionless coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupplyShape<T> {
    /// Flooded line over the full bearing length at shell angle `angle` (rad).
    AxialGroove {
        /// Shell angle, rad.
        angle: T,
    },
    /// Circular hole.
    Hole {
        /// Shell angle of the centre, rad.
        angle: T,
        /// Axial position of the centre, `z/R`.
        zeta: T,
        /// Hole radius over bearing radius, `d/(2R)`.
        radius: T,
    },
}

/// A flooded supply region and its pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupplyRegion<T> {
    /// Where it is.
    pub shape: SupplyShape<T>,
    /// Supply pressure, dimensionless (`p / p_ref`).
    pub pressure: T,
}

/// The supply regions of a bearing (at most [`MAX_SUPPLIES`]).
pub type Supplies<T> = heapless::Vec<SupplyRegion<T>, MAX_SUPPLIES>;

/// Adds `region` to `list`.
///
/// # Errors
/// [`KernelError::CapacityExceeded`] when the list is full;
/// [`InputField::Supply`] when the region's values are not finite, its
/// pressure is negative, or a hole radius is not positive.
pub fn push_supply<T: Real>(
    list: &mut Supplies<T>,
    region: SupplyRegion<T>,
) -> Result<(), KernelError> {
    let idx = list.len();
    let ok = region.pressure >= T::zero()
        && region.pressure.is_finite()
        && match region.shape {
            SupplyShape::AxialGroove { angle } => angle.is_finite(),
            SupplyShape::Hole {
                angle,
                zeta,
                radius,
            } => angle.is_finite() && zeta.is_finite() && radius > T::zero() && radius.is_finite(),
        };
    if !ok {
        return Err(KernelError::InvalidInput {
            field: InputField::Supply(idx),
        });
    }
    list.push(region)
        .map_err(|_| KernelError::CapacityExceeded {
            which: "supply regions",
            capacity: MAX_SUPPLIES,
        })
}

/// What holds at one node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NodeCondition<T> {
    /// An unknown of the film problem.
    Free,
    /// Axial edge at ambient pressure (dimensionless value).
    Edge(T),
    /// Inside supply region `index`, at its pressure (dimensionless value).
    Supply {
        /// Index of the region in the supply list.
        index: usize,
        /// Its pressure.
        pressure: T,
    },
}

impl<T: Copy> NodeCondition<T> {
    /// The prescribed pressure of a Dirichlet node, `None` for a free node.
    #[inline]
    pub fn fixed_pressure(&self) -> Option<T> {
        match *self {
            Self::Free => None,
            Self::Edge(p) => Some(p),
            Self::Supply { pressure, .. } => Some(pressure),
        }
    }
}

/// The condition at node `(i, j)`: edge, supply or free.
#[inline]
pub fn node_condition<T: Real>(
    grid: &Grid<T>,
    supplies: &[SupplyRegion<T>],
    ambient: T,
    i: usize,
    j: usize,
) -> NodeCondition<T> {
    if grid.axial_boundary() == AxialBoundary::Ambient && grid.is_edge_row(j) {
        return NodeCondition::Edge(ambient);
    }
    for (index, s) in supplies.iter().enumerate() {
        let cover = Cover::of(grid, &s.shape);
        if cover.covers(grid, i, cover.offset(grid, i), j) {
            return NodeCondition::Supply {
                index,
                pressure: s.pressure,
            };
        }
    }
    NodeCondition::Free
}

/// Calls `visit(k, condition)` for every node `k` of `grid`, column by
/// column, with the conditions of [`node_condition`]: each region's
/// nearest node once per sweep and its angular offset once per column,
/// instead of at every node.
pub fn for_each_node_condition<T: Real>(
    grid: &Grid<T>,
    supplies: &[SupplyRegion<T>],
    ambient: T,
    mut visit: impl FnMut(usize, NodeCondition<T>),
) {
    let mut covers: heapless::Vec<(Cover<T>, T), MAX_SUPPLIES> = heapless::Vec::new();
    for s in supplies {
        if covers.push((Cover::of(grid, &s.shape), T::zero())).is_err() {
            // More regions than a list holds: node by node.
            for i in 0..grid.n_theta() {
                for j in 0..grid.n_z() {
                    visit(
                        grid.index(i, j),
                        node_condition(grid, supplies, ambient, i, j),
                    );
                }
            }
            return;
        }
    }
    let ambient_edges = grid.axial_boundary() == AxialBoundary::Ambient;
    for i in 0..grid.n_theta() {
        for (cover, offset) in covers.iter_mut() {
            *offset = cover.offset(grid, i);
        }
        for j in 0..grid.n_z() {
            let condition = if ambient_edges && grid.is_edge_row(j) {
                NodeCondition::Edge(ambient)
            } else {
                covers
                    .iter()
                    .zip(supplies)
                    .position(|((cover, offset), _)| cover.covers(grid, i, *offset, j))
                    .map_or(NodeCondition::Free, |index| NodeCondition::Supply {
                        index,
                        pressure: supplies[index].pressure,
                    })
            };
            visit(grid.index(i, j), condition);
        }
    }
}

/// A supply shape with its grid lookups done: the node nearest to its
/// centre (column, and row for a hole).
#[derive(Debug, Clone, Copy)]
struct Cover<T> {
    shape: SupplyShape<T>,
    column: usize,
    row: usize,
}

impl<T: Real> Cover<T> {
    /// The lookups of `shape` on `grid`.
    fn of(grid: &Grid<T>, shape: &SupplyShape<T>) -> Self {
        let (column, row) = match *shape {
            SupplyShape::AxialGroove { angle } => (grid.nearest_theta_index(angle), 0),
            SupplyShape::Hole { angle, zeta, .. } => (
                grid.nearest_theta_index(angle),
                nearest_axial_index(grid, zeta),
            ),
        };
        Self {
            shape: *shape,
            column,
            row,
        }
    }

    /// The angular offset of grid column `i` from a hole's centre,
    /// wrapped into `(−π, π]` (0 for a groove).
    fn offset(&self, grid: &Grid<T>, i: usize) -> T {
        match self.shape {
            SupplyShape::AxialGroove { .. } => T::zero(),
            SupplyShape::Hole { angle, .. } => wrap_angle(grid.theta(i) - angle),
        }
    }

    /// Whether the shape floods node `(i, j)`, whose column's offset is
    /// `offset` ([`Cover::offset`]).
    fn covers(&self, grid: &Grid<T>, i: usize, offset: T, j: usize) -> bool {
        match self.shape {
            SupplyShape::AxialGroove { .. } => self.column == i,
            SupplyShape::Hole { zeta, radius, .. } => {
                let dz = grid.zeta(j) - zeta;
                // The nearest node always belongs to the hole.
                offset * offset + dz * dz <= radius * radius || (self.column == i && self.row == j)
            }
        }
    }
}

/// Axial index of the row nearest to `zeta`, clamped to the grid.
fn nearest_axial_index<T: Real>(grid: &Grid<T>, zeta: T) -> usize {
    let t = ((zeta + grid.half_width()) / grid.d_zeta()).round();
    let t = crate::scalar::to_f64(t);
    if t <= 0.0 {
        0
    } else {
        (t as usize).min(grid.n_z() - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_has_the_conditions_of_the_node_lookup() {
        // Overlapping regions (the first one wins), a hole across the
        // seam θ = 0 and one on the edge rows, on both axial boundaries.
        for boundary in [AxialBoundary::Ambient, AxialBoundary::Sealed] {
            let g = Grid::<f64>::new(16, 7, 1.0, boundary).unwrap();
            let mut s = Supplies::new();
            for (angle, zeta, radius) in [(6.2, 0.1, 0.5), (0.3, -0.2, 0.6), (3.0, 0.5, 0.3)] {
                let shape = SupplyShape::Hole {
                    angle,
                    zeta,
                    radius,
                };
                push_supply(
                    &mut s,
                    SupplyRegion {
                        shape,
                        pressure: angle,
                    },
                )
                .unwrap();
            }
            let shape = SupplyShape::AxialGroove { angle: 0.4 };
            push_supply(
                &mut s,
                SupplyRegion {
                    shape,
                    pressure: 9.0,
                },
            )
            .unwrap();
            let mut visited = 0;
            for_each_node_condition(&g, &s, 0.5, |k, condition| {
                let (i, j) = (k / g.n_z(), k % g.n_z());
                assert_eq!(
                    condition,
                    node_condition(&g, &s, 0.5, i, j),
                    "node {i}, {j}"
                );
                visited += 1;
            });
            assert_eq!(visited, g.len());
        }
    }

    #[test]
    fn groove_hole_and_edges() {
        let g = Grid::<f64>::new(12, 5, 1.0, AxialBoundary::Ambient).unwrap();
        let mut s = Supplies::new();
        push_supply(
            &mut s,
            SupplyRegion {
                shape: SupplyShape::AxialGroove {
                    angle: core::f64::consts::PI,
                },
                pressure: 2.0,
            },
        )
        .unwrap();
        // A tiny hole at θ = 90°, z = 0: only its nearest node.
        push_supply(
            &mut s,
            SupplyRegion {
                shape: SupplyShape::Hole {
                    angle: core::f64::consts::FRAC_PI_2,
                    zeta: 0.0,
                    radius: 1e-3,
                },
                pressure: 1.0,
            },
        )
        .unwrap();
        assert_eq!(
            node_condition(&g, &s, 0.0, 6, 2),
            NodeCondition::Supply {
                index: 0,
                pressure: 2.0
            }
        );
        assert_eq!(node_condition(&g, &s, 0.0, 6, 0), NodeCondition::Edge(0.0));
        assert_eq!(
            node_condition(&g, &s, 0.0, 3, 2),
            NodeCondition::Supply {
                index: 1,
                pressure: 1.0
            }
        );
        assert_eq!(node_condition(&g, &s, 0.0, 3, 1), NodeCondition::Free);
        assert_eq!(node_condition(&g, &s, 0.0, 5, 2), NodeCondition::Free);
        let bad = SupplyRegion {
            shape: SupplyShape::Hole {
                angle: 0.0,
                zeta: 0.0,
                radius: 0.0,
            },
            pressure: 1.0,
        };
        assert_eq!(
            push_supply(&mut s, bad),
            Err(KernelError::InvalidInput {
                field: InputField::Supply(2)
            })
        );
        for _ in 0..6 {
            push_supply(
                &mut s,
                SupplyRegion {
                    shape: SupplyShape::AxialGroove { angle: 0.0 },
                    pressure: 0.0,
                },
            )
            .unwrap();
        }
        assert!(matches!(
            push_supply(
                &mut s,
                SupplyRegion {
                    shape: SupplyShape::AxialGroove { angle: 0.0 },
                    pressure: 0.0
                }
            ),
            Err(KernelError::CapacityExceeded { .. })
        ));
    }

    #[test]
    fn sealed_edges_are_free() {
        let g = Grid::<f64>::new(12, 5, 1.0, AxialBoundary::Sealed).unwrap();
        let s: Supplies<f64> = Supplies::new();
        assert_eq!(node_condition(&g, &s, 0.0, 0, 0), NodeCondition::Free);
    }
}
