//! The damage laws on prescribed histories (`PHYSICS.md` §6): fields driven
//! by hand, so that the damage is known in closed form.
//!
//! * CDI: bubbles of known volume collapse at known steps; the index is the
//!   hand sum of `V_before/Δt` over those events, exactly (the same floating
//!   products in the same order), and a history without a collapse (growth,
//!   shrinkage without reaching zero, a full film throughout) gives none.
//! * Archard wear of the running surface: `Σ k p_asp |U| Δt` by hand.
//! * A tuple of both laws writes the same maps as each law alone.

use bigend_formulations::{ArchardWear, CavitationDamageIndex};
use bigend_kernel::damage::{CommittedStep, Damage, DamageLaw, Scales, StepObserver};
use bigend_kernel::grid::{AxialBoundary, Grid};
use bigend_kernel::supply::{SupplyRegion, SupplyShape};

const R: f64 = 0.02;
const C: f64 = 2e-5;
const P_REF: f64 = 1e6;

/// An 8 × 3 grid (24 nodes, the smallest the kernel takes), sealed edges:
/// every node is a film node (the edge rows with half areas).
fn grid() -> Grid<f64> {
    Grid::new(8, 3, 0.5, AxialBoundary::Sealed).unwrap()
}

/// One prescribed film state.
struct Fields {
    gap: Vec<f64>,
    void: Vec<f64>,
    pressure: Vec<f64>,
    asperity: Vec<f64>,
    supplies: Vec<SupplyRegion<f64>>,
}

impl Fields {
    fn new(n: usize) -> Self {
        Self {
            gap: vec![1.0; n],
            void: vec![0.0; n],
            pressure: vec![0.0; n],
            asperity: vec![0.0; n],
            supplies: Vec::new(),
        }
    }

    fn step<'a>(&'a self, grid: &'a Grid<f64>, u: f64, dt: f64) -> CommittedStep<'a, f64> {
        CommittedStep {
            grid,
            gap: &self.gap,
            void_fraction: &self.void,
            pressure: &self.pressure,
            asperity_pressure: &self.asperity,
            supplies: &self.supplies,
            scales: Scales {
                clearance: C,
                radius: R,
                pressure: P_REF,
            },
            sliding_speed: u,
            dt,
        }
    }
}

/// Runs `law` over `history` (fields and step length; the first entry is
/// the initial state) and returns its maps.
fn run<D: DamageLaw<f64>>(law: D, history: &[(Fields, f64)]) -> Vec<f64> {
    let g = grid();
    let n = g.len();
    let mut maps = vec![f64::NAN; Damage::<f64, D>::maps_len(n)];
    let mut state = vec![0.0; Damage::<f64, D>::state_len(n)];
    let mut damage = Damage::new(law, &g, &mut maps, &mut state).unwrap();
    let (first, rest) = history.split_first().unwrap();
    damage.start(&first.0.step(&g, 10.0, 0.0));
    for (fields, dt) in rest {
        damage.commit(&fields.step(&g, 10.0, *dt));
    }
    let out = (0..D::MAPS)
        .flat_map(|m| damage.map(m).unwrap().to_vec())
        .collect();
    drop(damage);
    out
}

/// Node area in m² of node `k` on `grid()`, as the law computes it.
fn area(k: usize) -> f64 {
    let g = grid();
    g.area(k % g.n_z()) * R * R
}

/// Three bubbles: node 4 (inner row) holds vapour from the start and
/// collapses at step 2; node 6 (edge row, half area) grows a bubble at step 1,
/// shrinks it at step 2 and collapses at step 3; node 9 collapses at
/// step 1, reforms vapour at step 2 and collapses again at step 3. Node 1
/// shrinks without collapse, node 2 stays full.
fn bubbles() -> Vec<(Fields, f64)> {
    let n = grid().len();
    let mut h = Vec::new();
    let mut f0 = Fields::new(n);
    f0.void[4] = 0.25;
    f0.gap[4] = 1.5;
    f0.void[9] = 0.125;
    f0.void[1] = 0.5;
    h.push((f0, 0.0));
    let mut f1 = Fields::new(n);
    f1.void[4] = 0.5;
    f1.gap[4] = 1.25;
    f1.void[6] = 0.375;
    f1.gap[6] = 2.0;
    f1.void[1] = 0.25;
    h.push((f1, 1e-4));
    let mut f2 = Fields::new(n);
    f2.void[6] = 0.125;
    f2.gap[6] = 1.75;
    f2.void[9] = 0.0625;
    f2.void[1] = 0.125;
    f2.pressure[4] = 3.0;
    h.push((f2, 5e-5));
    let mut f3 = Fields::new(n);
    f3.void[1] = 0.0625;
    h.push((f3, 2.5e-5));
    h
}

#[test]
fn cdi_equals_the_hand_sum_of_collapse_rates() {
    let maps = run(CavitationDamageIndex::default(), &bubbles());
    let n = grid().len();
    let (cdi, events) = maps.split_at(n);
    let v = |r: f64, h: f64, k: usize| r * (h * C) * area(k);
    let mut expected = vec![0.0; n];
    // Node 4: vapour 0.5 × 1.25 c at step 1, none at step 2 (Δt = 5e-5 s).
    expected[4] = v(0.5, 1.25, 4) / 5e-5;
    // Node 6: 0.125 × 1.75 c at step 2, none at step 3 (Δt = 2.5e-5 s).
    expected[6] = v(0.125, 1.75, 6) / 2.5e-5;
    // Node 9: 0.125 × 1 c at the start, none at step 1 (Δt = 1e-4 s); then
    // 0.0625 × 1 c at step 2, none at step 3.
    expected[9] = v(0.125, 1.0, 9) / 1e-4 + v(0.0625, 1.0, 9) / 2.5e-5;
    assert_eq!(cdi, &expected[..], "CDI map");
    let mut count = vec![0.0; n];
    (count[4], count[6], count[9]) = (1.0, 1.0, 2.0);
    assert_eq!(events, &count[..], "collapse events");
}

#[test]
fn no_collapse_no_damage() {
    // Growth and shrinkage that never reaches zero, and full films.
    let n = grid().len();
    let mut history = Vec::new();
    for (i, r) in [0.0, 0.1, 0.3, 0.2, 0.05, 0.4].into_iter().enumerate() {
        let mut f = Fields::new(n);
        f.void[5] = r + 0.01;
        f.void[7] = 0.5 * r + 0.02;
        f.pressure[3] = 2.0 + r;
        history.push((f, if i == 0 { 0.0 } else { 1e-4 }));
    }
    let maps = run(CavitationDamageIndex::default(), &history);
    assert!(maps.iter().all(|&x| x == 0.0), "{maps:?}");
}

#[test]
fn void_below_the_threshold_counts_as_full_film() {
    // r = 1e-7 ≤ 1e-6 after the step: the bubble has collapsed.
    let n = grid().len();
    let mut f0 = Fields::new(n);
    f0.void[2] = 0.25;
    let mut f1 = Fields::new(n);
    f1.void[2] = 1e-7;
    let maps = run(CavitationDamageIndex::default(), &[(f0, 0.0), (f1, 1e-4)]);
    assert_eq!(maps[2], 0.25 * C * area(2) / 1e-4);
    assert_eq!(maps[n + 2], 1.0);
}

/// A node flooded by a supply region loses its vapour by the boundary
/// condition: no event. Node 9 (column 3) collapses at step 1 under an
/// axial groove on column 3, so only its second collapse (step 3) counts.
#[test]
fn vapour_swallowed_by_a_supply_is_no_event() {
    let mut history = bubbles();
    history[1].0.supplies.push(SupplyRegion {
        shape: SupplyShape::AxialGroove {
            angle: grid().theta(3),
        },
        pressure: 0.5,
    });
    let maps = run(CavitationDamageIndex::default(), &history);
    let n = grid().len();
    assert_eq!(maps[9], 0.0625 * C * area(9) / 2.5e-5);
    assert_eq!(maps[n + 9], 1.0);
    // The other bubbles are untouched.
    assert_eq!(maps[n + 4], 1.0);
    assert_eq!(maps[n + 6], 1.0);
}

#[test]
fn archard_wear_equals_the_hand_sum() {
    // p_asp at nodes 0 and 11 over three steps, U = 10 m/s throughout.
    let n = grid().len();
    let k = 4.637e-18; // m²/N
    let mut history = vec![(Fields::new(n), 0.0)];
    let steps = [(20e6, 0.0, 1e-4), (35e6, 5e6, 2e-4), (0.0, 60e6, 5e-5)];
    for (p0, p11, dt) in steps {
        let mut f = Fields::new(n);
        f.asperity[0] = p0;
        f.asperity[11] = p11;
        history.push((f, dt));
    }
    let wear = run(ArchardWear { coefficient: k }, &history);
    let by_hand = |p: [f64; 3]| {
        k * p[0] * (10.0 * 1e-4) + k * p[1] * (10.0 * 2e-4) + k * p[2] * (10.0 * 5e-5)
    };
    let (w0, w11) = (by_hand([20e6, 35e6, 0.0]), by_hand([0.0, 5e6, 60e6]));
    // In seed 001 units: 4.637e-12 mm²/N × (20 MPa × 1 mm + 35 MPa × 2 mm) = 4.1733e-10 mm.
    assert!((w0 * 1e3 - 4.637e-12 * (20.0 * 1.0 + 35.0 * 2.0)).abs() < 1e-24);
    // Rounding only: the law sums in another order (1e-15 relative).
    assert!((wear[0] - w0).abs() <= 1e-15 * w0, "{} vs {w0}", wear[0]);
    assert!(
        (wear[11] - w11).abs() <= 1e-15 * w11,
        "{} vs {w11}",
        wear[11]
    );
    assert!(
        wear.iter()
            .enumerate()
            .all(|(k, &x)| k == 0 || k == 11 || x == 0.0)
    );
}

#[test]
fn a_tuple_of_laws_writes_each_laws_maps() {
    let mut history = bubbles();
    for (i, (f, _)) in history.iter_mut().enumerate() {
        f.asperity[3] = 1e6 * i as f64;
    }
    let cdi = run(CavitationDamageIndex::default(), &history);
    let archard = run(ArchardWear { coefficient: 1e-17 }, &history);
    let both = run(
        (
            CavitationDamageIndex::default(),
            ArchardWear { coefficient: 1e-17 },
        ),
        &history,
    );
    assert_eq!(both, [cdi, archard].concat());
    let law = (
        CavitationDamageIndex::<f64>::default(),
        ArchardWear { coefficient: 1e-17 },
    );
    let names: Vec<_> = (0..3).map(|m| law.map_info(m).unwrap().name).collect();
    assert_eq!(names, ["cdi_m3_per_s", "collapse_events", "wear_m"]);
    assert!(law.map_info(3).is_none());
}

#[test]
fn damage_storage_is_checked() {
    let g = grid();
    let (mut maps, mut state) = (vec![0.0; 47], vec![0.0; 24]);
    let short = Damage::new(CavitationDamageIndex::default(), &g, &mut maps, &mut state);
    assert!(short.is_err(), "48 map values are needed");
    let (mut maps, mut state) = (vec![0.0; 48], vec![0.0; 23]);
    let short = Damage::new(CavitationDamageIndex::default(), &g, &mut maps, &mut state);
    assert!(short.is_err(), "24 state values are needed");
    let (mut maps, mut state) = (vec![1.0; 48], vec![0.0; 24]);
    let ok = Damage::new(CavitationDamageIndex::default(), &g, &mut maps, &mut state).unwrap();
    assert!(
        ok.map(0).unwrap().iter().all(|&x| x == 0.0),
        "maps start at zero"
    );
    assert!(ok.map(2).is_none());
    assert!(ok.validate(g.len()).is_ok());
    assert!(ok.validate(g.len() + 1).is_err(), "another grid");
}
