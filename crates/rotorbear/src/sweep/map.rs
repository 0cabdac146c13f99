//! Regime maps: the motion class and elastoplastic contact over a 2-D grid, integrated
//! everywhere or refined where the regime changes.
//!
//! A map is a 2-D sweep ([`SweepSpec`], no continuation) whose points keep only their row of
//! the `points` table (no spectra, sections or peaks). With refinement the grid is covered
//! by a quadtree: the points of a coarse lattice (every `s`-th value of each axis, `s` a
//! power of two, plus the last value) are integrated first; a lattice cell whose four corners
//! disagree — on the map class ([`MapClass`]) or on whether a ball went elastoplastic — is
//! split in four at the next level (stride `s/2`), and only the new corners are integrated;
//! down to stride 1, the requested resolution. A cell whose corners agree is filled with
//! their verdict ([`fill`]). Which points a level integrates is a function of the verdicts of
//! the points before it only, so the map is deterministic; each level's points run in lanes
//! like any sweep's and are written in grid order.
//!
//! The decision for a cell reads only its own corners, so strips of coarse cells along the
//! first axis refine independently: a shard (`--shard K/N`) takes a contiguous run of coarse
//! intervals of the first axis and refines only its own cells. Points on the line two strips
//! share are integrated by both (the same bits); the merge keeps one, at the lowest level
//! either gave it, which is the level a single run integrates it at. Every table is in
//! (level, point) order, so the merged tables are the bytes of a single run.

use super::grid::{Axis, Grid};
use super::{Follow, PointOptions, Shard, SweepSpec};
use crate::case::Case;
use crate::tables::{ColumnType, Table, TableSchema};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Largest map (cells of the full-resolution grid) accepted without `force`.
pub const MAX_CELLS_WITHOUT_FORCE: u64 = super::grid::MAX_POINTS_WITHOUT_FORCE;

/// The class a map distinguishes, from a point's `motion` label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapClass {
    /// Period-1 (on any clock).
    Period1,
    /// Period-n, n > 1.
    PeriodN,
    /// Quasi-periodic.
    QuasiPeriodic,
    /// Chaotic.
    Chaotic,
    /// A fixed point (no excitation, e.g. at 0 rpm).
    Equilibrium,
    /// The classifier could not decide.
    Undetermined,
    /// The point failed (its `status` says why).
    Error,
}

impl MapClass {
    /// Every class, in legend order.
    pub const ALL: [MapClass; 7] = [
        MapClass::Period1,
        MapClass::PeriodN,
        MapClass::QuasiPeriodic,
        MapClass::Chaotic,
        MapClass::Equilibrium,
        MapClass::Undetermined,
        MapClass::Error,
    ];

    /// The class of a `motion` label (`period-1`, `period-3`, `chaotic`, `error`, …).
    pub fn of(motion: &str) -> MapClass {
        match motion {
            "period-1" => MapClass::Period1,
            "quasi-periodic" => MapClass::QuasiPeriodic,
            "chaotic" => MapClass::Chaotic,
            "equilibrium" => MapClass::Equilibrium,
            "error" => MapClass::Error,
            m if m.starts_with("period-") => MapClass::PeriodN,
            _ => MapClass::Undetermined,
        }
    }

    /// Its name (`period-1`, `period-n`, …).
    pub fn name(self) -> &'static str {
        match self {
            MapClass::Period1 => "period-1",
            MapClass::PeriodN => "period-n",
            MapClass::QuasiPeriodic => "quasi-periodic",
            MapClass::Chaotic => "chaotic",
            MapClass::Equilibrium => "equilibrium",
            MapClass::Undetermined => "undetermined",
            MapClass::Error => "error",
        }
    }

    /// One character for `map.json`'s class rows.
    pub fn code(self) -> char {
        match self {
            MapClass::Period1 => '1',
            MapClass::PeriodN => 'n',
            MapClass::QuasiPeriodic => 'q',
            MapClass::Chaotic => 'c',
            MapClass::Equilibrium => 'e',
            MapClass::Undetermined => 'u',
            MapClass::Error => 'x',
        }
    }

    /// The class of a [`MapClass::code`].
    pub fn from_code(c: char) -> Option<MapClass> {
        MapClass::ALL.into_iter().find(|k| k.code() == c)
    }
}

/// What the refinement compares at a point: its class and whether a ball went elastoplastic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Verdict {
    /// The map class.
    pub class: MapClass,
    /// At least one ball in elastoplastic contact in the steady window.
    pub elastoplastic: bool,
}

/// What defines a map (in `map.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapSpec {
    /// The 2-D sweep whose points the map integrates (all of them without refinement).
    pub sweep: SweepSpec,
    /// Stride of the coarse lattice (a power of two); 1 integrates the full grid.
    pub coarse_stride: u64,
}

/// The per-point options of a map: no companion rows (spectra, sections, peaks).
pub fn lean_point_options() -> PointOptions {
    PointOptions {
        spectrum_fmax: 1000.0,
        spectrum_bins: 0,
        max_peaks: 0,
        max_poincare: 0,
    }
}

/// The default coarse stride of an `na` × `nb` grid: the largest power of two that still
/// leaves at least 8 coarse intervals along the shorter axis (1 for small grids).
pub fn default_coarse_stride(na: usize, nb: usize) -> u64 {
    let n = (na.min(nb).saturating_sub(1) / 8).max(1) as u64;
    1 << (63 - n.leading_zeros())
}

impl MapSpec {
    /// The map of `case` over `params` (`KEY=RANGE` each, as `--param` takes them): exactly
    /// two numeric keys, each with at least two increasing values, at most
    /// [`MAX_CELLS_WITHOUT_FORCE`] cells unless `force`; refined from `coarse` (a power of
    /// two; default [`default_coarse_stride`]) when `refine`.
    pub fn new(
        case: Case,
        params: &[String],
        refine: bool,
        coarse: Option<u64>,
        force: bool,
    ) -> Result<MapSpec> {
        if params.len() != 2 {
            return Err(Error::invalid(
                "--param",
                params.join(" "),
                format!(
                    "a map needs exactly two swept parameters (given {}); a 1-D scan is `rotorbear sweep`",
                    params.len()
                ),
            ));
        }
        let axes = params
            .iter()
            .map(|p| Axis::parse(p, &case))
            .collect::<Result<Vec<_>>>()?;
        for (a, p) in axes.iter().zip(params) {
            if a.values.len() < 2 {
                return Err(Error::invalid(
                    "--param",
                    p,
                    "a map axis needs at least two values",
                ));
            }
            if a.values.windows(2).any(|w| w[1] <= w[0]) {
                return Err(Error::invalid(
                    "--param",
                    p,
                    "a map axis must increase (its cells lie between neighbouring values)",
                ));
            }
        }
        let cells = axes[0].values.len() as u64 * axes[1].values.len() as u64;
        if cells > MAX_CELLS_WITHOUT_FORCE && !force {
            return Err(Error::invalid(
                "--param",
                cells,
                format!("the map has more than {MAX_CELLS_WITHOUT_FORCE} cells; pass --force to run it anyway"),
            ));
        }
        let grid = Grid::new(axes, true)?;
        for i in [0, grid.len() - 1] {
            grid.case_at(&case, i)?;
        }
        let (na, nb) = (grid.axes[0].values.len(), grid.axes[1].values.len());
        let coarse_stride = if refine {
            let s = coarse.unwrap_or_else(|| default_coarse_stride(na, nb));
            if s == 0 || !s.is_power_of_two() {
                return Err(Error::invalid(
                    "--coarse",
                    s,
                    "the coarse stride is a power of two (1, 2, 4, 8, …)",
                ));
            }
            s
        } else {
            1
        };
        Ok(MapSpec {
            sweep: SweepSpec {
                case,
                grid,
                follow: Follow::None,
                point: lean_point_options(),
            },
            coarse_stride,
        })
    }

    /// Values along each axis: (first, second).
    pub fn dims(&self) -> (usize, usize) {
        let a = &self.sweep.grid.axes;
        (a[0].values.len(), a[1].values.len())
    }

    /// Cells (points of the full-resolution grid).
    pub fn cells(&self) -> u64 {
        self.sweep.grid.len()
    }

    /// Grid index of the point (`i` along the first axis, `j` along the second).
    pub fn index(&self, i: usize, j: usize) -> u64 {
        (i * self.dims().1 + j) as u64
    }

    /// The `points` table's schema: the sweep's, then `level` (the refinement level that
    /// integrated the point, 0 for the coarse lattice).
    pub fn schema(&self) -> TableSchema {
        let mut s = self.sweep.schemas().swap_remove(0);
        s.columns.push(("level".into(), ColumnType::Int));
        s
    }

    /// The first-axis index range `[lo, hi]` (inclusive) of `shard`'s strip of coarse cells;
    /// the whole axis without a shard. A shard with no coarse interval is refused.
    pub fn strip(&self, shard: Option<Shard>) -> Result<(usize, usize)> {
        let (na, _) = self.dims();
        let Some(shard) = shard else {
            return Ok((0, na - 1));
        };
        let lat = lattice(na, self.coarse_stride as usize);
        let intervals = lat.len() as u64 - 1;
        if shard.count > intervals {
            return Err(Error::invalid(
                "--shard",
                format!("{}/{}", shard.index, shard.count),
                format!("this map has {intervals} coarse intervals along its first axis: at most that many shards"),
            ));
        }
        let (a, b) = shard.range(intervals);
        Ok((lat[a as usize], lat[b as usize]))
    }
}

/// Indices `0, h, 2h, …` below `n`, and `n − 1`.
fn lattice(n: usize, h: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).step_by(h.max(1)).collect();
    if v.last() != Some(&(n - 1)) {
        v.push(n - 1);
    }
    v
}

/// A lattice cell: first-axis indices `i0 < i1`, second-axis `j0 < j1`, corners included.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cell {
    /// First-axis index of the low edge.
    pub i0: usize,
    /// First-axis index of the high edge.
    pub i1: usize,
    /// Second-axis index of the low edge.
    pub j0: usize,
    /// Second-axis index of the high edge.
    pub j1: usize,
}

impl Cell {
    fn corners(&self) -> [(usize, usize); 4] {
        [
            (self.i0, self.j0),
            (self.i1, self.j0),
            (self.i0, self.j1),
            (self.i1, self.j1),
        ]
    }

    /// Split points of `[a, b]` at stride `h`: `a`, the middle `a + h/2` when inside, `b`.
    fn split(a: usize, b: usize, h: usize) -> Vec<usize> {
        let m = a + h / 2;
        if h >= 2 && m < b {
            vec![a, m, b]
        } else {
            vec![a, b]
        }
    }
}

/// The quadtree over one strip of a map: which points each level integrates.
#[derive(Debug, Clone)]
pub struct Refinement {
    nb: usize,
    /// Stride of the current level.
    stride: usize,
    /// Level number of the current level (0: coarse lattice).
    level: u32,
    /// The cells of the current level (their corners are integrated before [`Self::advance`]).
    cells: Vec<Cell>,
}

impl Refinement {
    /// The coarse level of `spec` over the first-axis strip `[lo, hi]` (see
    /// [`MapSpec::strip`]), and its points in grid order.
    pub fn start(spec: &MapSpec, (lo, hi): (usize, usize)) -> (Refinement, Vec<u64>) {
        let (na, nb) = spec.dims();
        let h = spec.coarse_stride as usize;
        let la: Vec<usize> = lattice(na, h)
            .into_iter()
            .filter(|&i| i >= lo && i <= hi)
            .collect();
        let lb = lattice(nb, h);
        let mut cells = Vec::new();
        for a in la.windows(2) {
            for b in lb.windows(2) {
                cells.push(Cell {
                    i0: a[0],
                    i1: a[1],
                    j0: b[0],
                    j1: b[1],
                });
            }
        }
        let points = la
            .iter()
            .flat_map(|&i| lb.iter().map(move |&j| (i * nb + j) as u64))
            .collect();
        let r = Refinement {
            nb,
            stride: h,
            level: 0,
            cells,
        };
        (r, points)
    }

    /// The current level's number.
    pub fn level(&self) -> u32 {
        self.level
    }

    /// Moves to the next level, given the verdicts of every point integrated so far
    /// (`known`; every corner of the current cells must be there): `final_cells` receives the
    /// current cells that are not split (their corners agree, or they cannot be split), and
    /// the result is the next level's new points in grid order — `None` when no cell is split
    /// (the map is complete).
    pub fn advance(
        &mut self,
        known: &dyn Fn(u64) -> Option<Verdict>,
        final_cells: &mut dyn FnMut(&Cell, u32),
    ) -> Result<Option<Vec<u64>>> {
        let nb = self.nb;
        let idx = |(i, j): (usize, usize)| (i * nb + j) as u64;
        let mut next = Vec::new();
        for c in &self.cells {
            let v = c
                .corners()
                .map(|p| known(idx(p)).ok_or_else(|| missing_corner(idx(p))));
            let mut vs = Vec::with_capacity(4);
            for x in v {
                vs.push(x?);
            }
            let agree = vs.iter().all(|x| *x == vs[0]);
            let si = Cell::split(c.i0, c.i1, self.stride);
            let sj = Cell::split(c.j0, c.j1, self.stride);
            if agree || (si.len() == 2 && sj.len() == 2) {
                final_cells(c, self.level);
                continue;
            }
            for a in si.windows(2) {
                for b in sj.windows(2) {
                    next.push(Cell {
                        i0: a[0],
                        i1: a[1],
                        j0: b[0],
                        j1: b[1],
                    });
                }
            }
        }
        if next.is_empty() {
            self.cells.clear();
            return Ok(None);
        }
        let mut points: Vec<u64> = next
            .iter()
            .flat_map(|c| c.corners().map(idx))
            .filter(|&p| known(p).is_none())
            .collect();
        points.sort_unstable();
        points.dedup();
        self.cells = next;
        self.stride /= 2;
        self.level += 1;
        Ok(Some(points))
    }
}

fn missing_corner(point: u64) -> Error {
    Error::invalid(
        "points",
        point,
        "a corner of a refined cell was never integrated: the map's points table is incomplete",
    )
}

/// The whole map: a verdict and an x peak-to-peak for every cell of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Filled {
    /// Values along the first axis.
    pub na: usize,
    /// Values along the second axis.
    pub nb: usize,
    /// Verdict of cell `i · nb + j`.
    pub verdicts: Vec<Verdict>,
    /// x peak-to-peak (m): integrated, or interpolated (bilinearly in its logarithm) from the
    /// corners of the cell that filled it.
    pub x_pp: Vec<f64>,
    /// Whether the cell was integrated (else filled).
    pub integrated: Vec<bool>,
    /// Points each level integrated.
    pub level_points: Vec<u64>,
}

/// One integrated point as the map reads it from its `points` table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Its verdict.
    pub verdict: Verdict,
    /// x peak-to-peak (m).
    pub x_pp: f64,
    /// The level that integrated it.
    pub level: u32,
}

/// The integrated points of a map's `points` table, by grid index.
pub fn samples(table: &Table) -> Result<BTreeMap<u64, Sample>> {
    let bad = |c: &str| Error::invalid("points", c, "the map's points table lacks this column");
    let point = table.ints("point").ok_or_else(|| bad("point"))?;
    let motion = table.texts("motion").ok_or_else(|| bad("motion"))?;
    let balls = table
        .ints("max_elastoplastic_balls")
        .ok_or_else(|| bad("max_elastoplastic_balls"))?;
    let xpp = table.floats("x_pp").ok_or_else(|| bad("x_pp"))?;
    let level = table.ints("level").ok_or_else(|| bad("level"))?;
    Ok((0..table.rows())
        .map(|r| {
            (
                point[r] as u64,
                Sample {
                    verdict: Verdict {
                        class: MapClass::of(&motion[r]),
                        elastoplastic: balls[r] > 0,
                    },
                    x_pp: xpp[r],
                    level: level[r] as u32,
                },
            )
        })
        .collect())
}

/// Fills the map of `spec` from its integrated points: the quadtree replayed over the whole
/// grid, each unsplit cell painted with its corners' verdict, coarse levels first (a finer
/// cell overrides), integrated points keeping their own.
pub fn fill(spec: &MapSpec, points: &BTreeMap<u64, Sample>) -> Result<Filled> {
    let (na, nb) = spec.dims();
    let n = na * nb;
    let mut verdicts = vec![None; n];
    let mut x_pp = vec![f64::NAN; n];
    let (mut tree, _) = Refinement::start(spec, spec.strip(None)?);
    let known = |p: u64| points.get(&p).map(|s| s.verdict);
    let mut painted: Vec<Cell> = Vec::new();
    let mut paint = |c: &Cell, _level: u32| painted.push(*c);
    while tree.advance(&known, &mut paint)?.is_some() {}
    let mut level_points = vec![
        0u64;
        points
            .values()
            .map(|s| s.level as usize + 1)
            .max()
            .unwrap_or(0)
    ];
    for s in points.values() {
        level_points[s.level as usize] += 1;
    }
    // cells come level by level, coarse first: a finer cell paints over a coarser one
    let log = |p: (usize, usize)| {
        points
            .get(&((p.0 * nb + p.1) as u64))
            .map_or(f64::NAN, |s| s.x_pp.max(1e-300).log10())
    };
    for c in &painted {
        let v = points[&((c.i0 * nb + c.j0) as u64)].verdict;
        let [a, b, d, e] = c.corners().map(log);
        for i in c.i0..=c.i1 {
            let s = (i - c.i0) as f64 / (c.i1 - c.i0) as f64;
            for j in c.j0..=c.j1 {
                let t = (j - c.j0) as f64 / (c.j1 - c.j0) as f64;
                let k = i * nb + j;
                verdicts[k] = Some(v);
                let l =
                    (1.0 - s) * (1.0 - t) * a + s * (1.0 - t) * b + (1.0 - s) * t * d + s * t * e;
                x_pp[k] = 10f64.powf(l);
            }
        }
    }
    let mut integrated = vec![false; n];
    for (&p, s) in points {
        let k = p as usize;
        if k >= n {
            return Err(Error::invalid(
                "points",
                p,
                "a point index outside the map's grid",
            ));
        }
        verdicts[k] = Some(s.verdict);
        x_pp[k] = s.x_pp;
        integrated[k] = true;
    }
    let verdicts = verdicts
        .into_iter()
        .enumerate()
        .map(|(k, v)| v.ok_or_else(|| missing_corner(k as u64)))
        .collect::<Result<Vec<_>>>()?;
    Ok(Filled {
        na,
        nb,
        verdicts,
        x_pp,
        integrated,
        level_points,
    })
}

/// One axis of a map, as `map.json` states it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapAxis {
    /// The case key.
    pub key: String,
    /// Number of values.
    pub count: usize,
    /// First value.
    pub first: f64,
    /// Last value.
    pub last: f64,
}

/// What a finished map found (in `map.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapSummary {
    /// The two axes, first (outer) one first.
    pub grid: Vec<MapAxis>,
    /// Cells of the full-resolution grid.
    pub cells: u64,
    /// Points integrated.
    pub integrated: u64,
    /// `integrated / cells`.
    pub fraction_integrated: f64,
    /// Points integrated at each refinement level (level 0: the coarse lattice).
    pub level_points: Vec<u64>,
    /// Cells of each class (by [`MapClass::name`]).
    pub class_cells: BTreeMap<String, u64>,
    /// Cells with elastoplastic contact.
    pub elastoplastic_cells: u64,
    /// The classes, one string per first-axis value, one [`MapClass::code`] per second-axis
    /// value.
    pub class_rows: Vec<String>,
    /// Elastoplastic contact, the same layout: `1` where a ball went elastoplastic, `0` else.
    pub elastoplastic_rows: Vec<String>,
}

impl MapSummary {
    /// The summary of a filled map of `spec`.
    pub fn of(spec: &MapSpec, f: &Filled) -> MapSummary {
        let axes = &spec.sweep.grid.axes;
        let mut class_cells = BTreeMap::new();
        for v in &f.verdicts {
            *class_cells.entry(v.class.name().to_string()).or_insert(0) += 1;
        }
        let rows = |g: &dyn Fn(&Verdict) -> char| -> Vec<String> {
            f.verdicts
                .chunks(f.nb)
                .map(|r| r.iter().map(g).collect())
                .collect()
        };
        let integrated = f.integrated.iter().filter(|x| **x).count() as u64;
        MapSummary {
            grid: axes
                .iter()
                .map(|a| MapAxis {
                    key: a.key.clone(),
                    count: a.values.len(),
                    first: a.values[0],
                    last: *a.values.last().expect("at least two values"),
                })
                .collect(),
            cells: spec.cells(),
            integrated,
            fraction_integrated: integrated as f64 / spec.cells() as f64,
            level_points: f.level_points.clone(),
            class_cells,
            elastoplastic_cells: f.verdicts.iter().filter(|v| v.elastoplastic).count() as u64,
            class_rows: rows(&|v| v.class.code()),
            elastoplastic_rows: rows(&|v| if v.elastoplastic { '1' } else { '0' }),
        }
    }
}

/// The onset of elastoplastic contact: for each second-axis value (column `j`), the lowest
/// first-axis index whose cell is elastoplastic (`None` where none is).
pub fn onset_indices(f: &Filled) -> Vec<Option<usize>> {
    (0..f.nb)
        .map(|j| (0..f.na).find(|&i| f.verdicts[i * f.nb + j].elastoplastic))
        .collect()
}
