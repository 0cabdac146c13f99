//! Which of the paper's unstated choices reproduce it: the assumption study.
//!
//! A factorial over deflection sharing {split, whole} × damping {0, 30, 100, 300 N·s/m} × cage
//! kinematics {pitch-diameter, gamma-zero}: 16 variants. Each recalibrates S_y to the onset
//! mass 1.46 kg at 2500 rpm (with the plan's run length), runs the whole study without
//! figures, judges every claim with the same thresholds, and adds the linearised modes'
//! predicted critical speeds (f = 1X at 1.42 kg) and resonance masses (f = BPF at 2500 rpm).
//! Rows go to `assumptions.csv` ([`run_study`]), read back ranked by [`read_study`].

pub use super::modefacts::{mode_facts, ModeFacts};
use super::{claims, Plan, Status};
use crate::calibrate::{calibrate_onset, OnsetCalibration};
use crate::case::{CageKinematics, Case, DeflectionSharing};
use crate::tables::{quote, split_csv, unquote};
use crate::{Error, Result};
use std::fmt::Display;
use std::path::{Path, PathBuf};

/// Damping levels of the study (N·s/m).
pub const DAMPING: [f64; 4] = [0.0, 30.0, 100.0, 300.0];

/// One variant of the factorial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// How the interference is shared between the inner and outer contact.
    pub sharing: DeflectionSharing,
    /// Rotor damping (N·s/m).
    pub damping: f64,
    /// Cage speed model.
    pub cage: CageKinematics,
}

/// The case-file label of a cage speed model (`bearing.cage_kinematics`).
pub fn cage_label(c: CageKinematics) -> &'static str {
    match c {
        CageKinematics::PitchDiameter => "pitch-diameter",
        CageKinematics::GammaZero => "gamma-zero",
    }
}

impl Variant {
    /// Directory and row name, e.g. `whole-c30-pitch-diameter`.
    pub fn name(&self) -> String {
        format!(
            "{}-c{}-{}",
            self.sharing.label(),
            self.damping,
            cage_label(self.cage)
        )
    }

    /// `base` with this variant's choices (not yet recalibrated).
    pub fn case(&self, base: &Case) -> Result<Case> {
        let mut case = base.clone();
        case.set("contact.deflection_sharing", self.sharing.label())?;
        case.set("rotor.damping", &format!("{:?}", self.damping))?;
        case.set("bearing.cage_kinematics", cage_label(self.cage))?;
        case.validate()?;
        Ok(case)
    }
}

/// The 16 variants, in factorial order (sharing, damping, cage).
pub fn all_variants() -> Vec<Variant> {
    let mut v = Vec::new();
    for sharing in [DeflectionSharing::Split, DeflectionSharing::Whole] {
        for damping in DAMPING {
            for cage in [CageKinematics::PitchDiameter, CageKinematics::GammaZero] {
                v.push(Variant {
                    sharing,
                    damping,
                    cage,
                });
            }
        }
    }
    v
}

/// Directory of a variant's runs under the report's `out`.
pub fn variant_root(out: &Path, name: &str) -> PathBuf {
    out.join("assumptions").join(name)
}

/// A claim's verdict in the assumption table.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The claim (its column header).
    pub statement: String,
    /// Whether the variant agrees with the paper on it, differs, or is fragile there
    /// ([`super::robust`]).
    pub status: Status,
}

impl Verdict {
    /// Whether the variant agrees (robustly) with the paper on the claim.
    pub fn agrees(&self) -> bool {
        self.status == Status::Agrees
    }
}

/// One row of `assumptions.csv`: a variant, its calibration, its modes and its verdicts.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRow {
    /// The variant's name ([`Variant::name`]).
    pub variant: String,
    /// The grids the study ran with ([`Plan::name`]).
    pub grids: String,
    /// `contact.deflection_sharing` label.
    pub deflection_sharing: String,
    /// Rotor damping (N·s/m).
    pub damping: f64,
    /// `bearing.cage_kinematics` label.
    pub cage_kinematics: String,
    /// The calibrated yield stress S_y (Pa).
    pub yield_stress: f64,
    /// The onset mass the calibration reached (kg; NaN when it failed).
    pub onset_mass: f64,
    /// The linearised modes' predictions.
    pub facts: ModeFacts,
    /// What went wrong, if anything (a failed calibration or study); empty otherwise.
    pub note: String,
    /// The verdict on every claim (none when the variant's study failed).
    pub verdicts: Vec<Verdict>,
}

impl StudyRow {
    /// How many claims the variant agrees on (fragile ones not counted).
    pub fn agreed(&self) -> usize {
        self.verdicts.iter().filter(|c| c.agrees()).count()
    }

    /// How many of its claims are fragile.
    pub fn fragile(&self) -> usize {
        self.verdicts
            .iter()
            .filter(|c| c.status == Status::Fragile)
            .count()
    }
}

const FIXED_COLUMNS: [&str; 19] = [
    "variant",
    "grids",
    "deflection_sharing",
    "damping_n_s_per_m",
    "cage_kinematics",
    "yield_stress_pa",
    "onset_mass_kg",
    "claims_agreed",
    "claims_total",
    "f_x_1.42kg_hz",
    "f_y_1.42kg_hz",
    "critical_speed_x_1x_rpm",
    "critical_speed_y_1x_rpm",
    "resonance_mass_x_bpf_kg",
    "resonance_mass_y_bpf_kg",
    "ball_pass_2500rpm_hz",
    "f_x_1.66kg_hz",
    "f_y_0.92kg_hz",
    "note",
];

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:?}")
    } else {
        String::new()
    }
}

fn write_table(path: &Path, rows: &[StudyRow]) -> Result<()> {
    let mut s = FIXED_COLUMNS.join(",");
    if let Some(r) = rows.first() {
        for c in &r.verdicts {
            s.push(',');
            s.push_str(&quote(&c.statement));
        }
    }
    s.push('\n');
    for r in rows {
        let f = &r.facts;
        let cells = [
            r.variant.clone(),
            r.grids.clone(),
            r.deflection_sharing.clone(),
            num(r.damping),
            r.cage_kinematics.clone(),
            num(r.yield_stress),
            num(r.onset_mass),
            r.agreed().to_string(),
            r.verdicts.len().to_string(),
            num(f.f_142.0),
            num(f.f_142.1),
            num(f.critical_1x.0),
            num(f.critical_1x.1),
            num(f.resonance_bpf.0),
            num(f.resonance_bpf.1),
            num(f.bpf),
            num(f.f_paper_masses.0),
            num(f.f_paper_masses.1),
            quote(&r.note),
        ];
        s.push_str(&cells.join(","));
        for c in &r.verdicts {
            s.push(',');
            s.push_str(c.status.label());
        }
        s.push('\n');
    }
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |source| Error::Io { path, source }
    };
    let tmp = path.with_extension("csv.partial");
    std::fs::write(&tmp, s).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// The variants named in `only`, all of them when it is empty (names are
/// [`Variant::name`]s; unknown ones select nothing).
pub fn select(only: &[String]) -> Vec<Variant> {
    all_variants()
        .into_iter()
        .filter(|v| only.is_empty() || only.contains(&v.name()))
        .collect()
}

/// S_y calibrated to the onset mass 1.46 kg at 2500 rpm with the plan's sweep run length:
/// (S_y in Pa, onset mass in kg, note). A failed calibration keeps `case`'s S_y, an onset
/// mass of NaN and says why in the note.
pub fn calibrate(case: &Case, plan: &Plan) -> Result<(f64, f64, String)> {
    let sy = case.contact.yield_stress;
    let mut cal = case.clone();
    cal.set("simulation.duration", &format!("{:?}", plan.duration))?;
    cal.set("speed.rpm", "2500")?;
    let spec = OnsetCalibration {
        parameter: "contact.yield_stress".into(),
        bracket: (0.8 * sy, 1.25 * sy),
        target_mass: 1.46,
        mass_range: (0.2, 2.5),
        mass_resolution: 0.01,
        parameter_resolution: 1e-3,
    };
    Ok(match calibrate_onset(&cal, &spec) {
        Ok(c) => (c.value, c.onset_mass, String::new()),
        Err(e) => (
            sy,
            f64::NAN,
            format!("calibration failed ({e}); S_y kept at {sy:e} Pa"),
        ),
    })
}

/// Runs the study of the `variants` into `out/assumptions/<variant>/` and writes
/// `out/assumptions.csv`. `run_variant(name, case_file, root)` runs one variant's
/// [`super::VariantRuns`] (without figures) from its recalibrated case file into `root`; a
/// variant whose runs fail gets a row with no verdicts and the error in its note. `progress`
/// receives one line per stage.
pub fn run_study<E: From<Error> + Display>(
    base: &Case,
    out: &Path,
    plan: &Plan,
    variants: &[Variant],
    progress: &dyn Fn(&str),
    run_variant: impl Fn(&str, &Path, &Path) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let cases = variants
        .iter()
        .map(|v| v.case(base))
        .collect::<Result<Vec<_>>>()?;
    progress(&format!(
        "[assumptions] calibrating S_y for {} variants",
        variants.len()
    ));
    // The calibrations are serial bisections (one simulation at a time), so they run side by
    // side, one variant per core; each is independent of the others, so the results do not
    // depend on the thread count.
    use rayon::prelude::*;
    let calibrations: Vec<(f64, f64, String)> = cases
        .par_iter()
        .map(|case| calibrate(case, plan))
        .collect::<Result<_>>()?;
    let mut rows = Vec::new();
    for (i, ((v, mut case), (yield_stress, onset_mass, mut note))) in
        variants.iter().zip(cases).zip(calibrations).enumerate()
    {
        let name = v.name();
        progress(&format!(
            "[assumptions {}/{}] {name}: S_y = {yield_stress:e} Pa",
            i + 1,
            variants.len()
        ));
        case.set("contact.yield_stress", &format!("{yield_stress:?}"))?;
        case.validate()?;
        let root = variant_root(out, &name);
        let io = |path: &Path| {
            let path = path.display().to_string();
            move |source| Error::Io { path, source }
        };
        std::fs::create_dir_all(&root).map_err(io(&root))?;
        let file = root.join("case.toml");
        std::fs::write(&file, case.to_toml()).map_err(io(&file))?;
        let verdicts = match run_variant(&name, &file, &root) {
            Ok(()) => claims(&root)?
                .into_iter()
                .map(|c| Verdict {
                    statement: c.statement,
                    status: c.status,
                })
                .collect(),
            Err(e) => {
                let msg = format!("study failed: {e}");
                note = if note.is_empty() {
                    msg
                } else {
                    format!("{note}; {msg}")
                };
                Vec::new()
            }
        };
        rows.push(StudyRow {
            variant: name,
            grids: plan.name.to_string(),
            deflection_sharing: v.sharing.label().to_string(),
            damping: v.damping,
            cage_kinematics: cage_label(v.cage).to_string(),
            yield_stress,
            onset_mass,
            facts: mode_facts(&case)?,
            note,
            verdicts,
        });
    }
    Ok(write_table(&out.join("assumptions.csv"), &rows)?)
}

/// Reads `out/assumptions.csv` when it was written with `plan`'s grids (else `None`, as when
/// there is none); rows ranked by claims agreed (ties keep the factorial order).
pub fn read_study(out: &Path, plan: &Plan) -> Result<Option<Vec<StudyRow>>> {
    let path = out.join("assumptions.csv");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(None);
    };
    let mut lines = text.lines();
    let header: Vec<String> = split_csv(lines.next().unwrap_or(""))
        .into_iter()
        .map(unquote)
        .collect();
    let nfixed = FIXED_COLUMNS.len();
    if header.len() < nfixed || header[..nfixed] != FIXED_COLUMNS.map(String::from) {
        return Err(Error::ForeignTable {
            path: path.display().to_string(),
            kind: "an assumptions table",
            columns: FIXED_COLUMNS.join(","),
        });
    }
    let mut rows: Vec<StudyRow> = lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            let cells: Vec<String> = split_csv(l).into_iter().map(unquote).collect();
            let text = |i: usize| cells.get(i).cloned().unwrap_or_default();
            let num = |i: usize| text(i).parse().unwrap_or(f64::NAN);
            StudyRow {
                variant: text(0),
                grids: text(1),
                deflection_sharing: text(2),
                damping: num(3),
                cage_kinematics: text(4),
                yield_stress: num(5),
                onset_mass: num(6),
                facts: ModeFacts {
                    f_142: (num(9), num(10)),
                    critical_1x: (num(11), num(12)),
                    resonance_bpf: (num(13), num(14)),
                    bpf: num(15),
                    f_paper_masses: (num(16), num(17)),
                },
                note: text(18),
                verdicts: header[nfixed..]
                    .iter()
                    .zip(cells.iter().skip(nfixed))
                    .map(|(h, c)| Verdict {
                        statement: h.clone(),
                        status: Status::parse(c).unwrap_or(Status::Differs),
                    })
                    .collect(),
            }
        })
        .collect();
    if rows.first().is_none_or(|r| r.grids != plan.name) {
        return Ok(None);
    }
    rows.sort_by_key(|r| std::cmp::Reverse(r.agreed()));
    Ok(Some(rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factorial_has_sixteen_distinct_variants() {
        let v = all_variants();
        assert_eq!(v.len(), 16);
        let mut names: Vec<String> = v.iter().map(Variant::name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 16);
        assert!(names.contains(&"whole-c30-pitch-diameter".to_string()));
    }

    #[test]
    fn a_written_table_reads_back_ranked() {
        let dir = std::env::temp_dir().join(format!("rotorbear-study-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let row = |name: &str, agrees: &[bool]| StudyRow {
            variant: name.into(),
            grids: "quick".into(),
            deflection_sharing: "split".into(),
            damping: 30.0,
            cage_kinematics: "gamma-zero".into(),
            yield_stress: 1.3e8,
            onset_mass: f64::NAN,
            facts: ModeFacts {
                critical_1x: (f64::NAN, 9000.0),
                ..ModeFacts::default()
            },
            note: "a, \"quoted\" note".into(),
            verdicts: agrees
                .iter()
                .enumerate()
                .map(|(i, a)| Verdict {
                    statement: format!("claim {i}, with a comma"),
                    status: Status::of(*a),
                })
                .collect(),
        };
        let rows = [row("a", &[false, true]), row("b", &[true, true])];
        write_table(&dir.join("assumptions.csv"), &rows).unwrap();
        let back = read_study(&dir, &Plan::QUICK).unwrap().unwrap();
        assert_eq!(back[0].variant, "b");
        assert_eq!(back[1].verdicts, rows[0].verdicts);
        assert_eq!(back[1].note, rows[0].note);
        assert!(back[1].onset_mass.is_nan() && back[1].facts.critical_1x.0.is_nan());
        assert_eq!(back[1].facts.critical_1x.1, 9000.0);
        assert!(read_study(&dir, &Plan::FULL).unwrap().is_none());
        std::fs::write(dir.join("assumptions.csv"), "variant,other\n").unwrap();
        let e = read_study(&dir, &Plan::QUICK).unwrap_err().to_string();
        assert!(
            e.contains("not an assumptions table of this version"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
