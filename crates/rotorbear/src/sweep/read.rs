//! Reading a finished sweep directory back: its manifest and its tables, typed.

use super::Manifest;
use crate::tables::{invalid_data, io, read_parquet, Table};
use crate::Result;
use std::path::Path;

/// The manifest `sweep.json` of the sweep directory `dir`.
pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    let path = dir.join("sweep.json");
    let text = std::fs::read_to_string(&path).map_err(|e| io(&path, e))?;
    serde_json::from_str(&text)
        .map_err(|e| invalid_data(&path, format!("not a rotorbear sweep manifest: {e}")))
}

/// The table `name` (`points`, `peaks`, `poincare`, `spectra` or `timing`) of the sweep
/// directory `dir`, typed: `NAME.csv` when it is there (its column types from the sweep's
/// `sweep.json`), else `NAME.parquet` (`sweep --parquet-only`, `reproduce` without `--keep`;
/// the same columns and values). `Ok(None)` when the directory holds neither file; a file
/// that cannot be read, or a cell that is not of its column's type, is an error naming it.
pub fn read_table(dir: &Path, name: &str) -> Result<Option<Table>> {
    let csv = dir.join(format!("{name}.csv"));
    if csv.is_file() {
        let manifest = read_manifest(dir)?;
        let schema = manifest
            .spec
            .schemas()
            .into_iter()
            .find(|s| s.name == name)
            .ok_or_else(|| invalid_data(&csv, format!("a sweep has no table `{name}`")))?;
        return Table::read_csv(schema, &csv).map(Some);
    }
    let parquet = dir.join(format!("{name}.parquet"));
    if parquet.is_file() {
        return read_parquet(&parquet).map(Some);
    }
    Ok(None)
}

/// The `points` table of the sweep directory `dir` ([`read_table`]); an error naming
/// `points.csv` when the directory holds no points table.
pub fn read_points(dir: &Path) -> Result<Table> {
    read_table(dir, "points")?.ok_or_else(|| {
        io(
            &dir.join("points.csv"),
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                "no points table (points.csv or points.parquet): not a finished sweep directory",
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{run, RunOptions, SweepSpec};

    /// A sweep's tables read back from CSV and from Parquet are the same typed tables, and
    /// the ones the in-memory sweep gives; integral floats are written plainly (`1`, `2`).
    #[test]
    fn the_tables_read_back_from_csv_and_parquet_alike() {
        let case = crate::simulate::short_paper_case("0.05");
        let spec = SweepSpec::one_axis(case, "rotor.mass=1.0,1.5,2.0").unwrap();
        let dir = std::env::temp_dir().join(format!("rotorbear-read-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        run(&spec, &dir, &RunOptions::default(), &|_, _| {}).unwrap();
        let memory = crate::sweep::memory::run_in_memory(&spec, &|_, _| {}).unwrap();
        let text = std::fs::read_to_string(dir.join("points.csv")).unwrap();
        for name in ["points", "peaks", "poincare", "spectra"] {
            let from_csv = read_table(&dir, name).unwrap().unwrap();
            std::fs::remove_file(dir.join(format!("{name}.csv"))).unwrap();
            let from_parquet = read_table(&dir, name).unwrap().unwrap();
            // the CSV texts: NaN cells compare equal as empty cells
            assert_eq!(from_csv.schema, from_parquet.schema, "{name}");
            assert_eq!(from_csv.csv_rows(), from_parquet.csv_rows(), "{name}");
            let same = memory.iter().find(|t| t.schema.name == name).unwrap();
            assert_eq!(same.csv_rows(), from_csv.csv_rows(), "{name}");
        }
        let points = read_points(&dir).unwrap();
        assert_eq!(points.floats("rotor.mass"), Some(&[1.0, 1.5, 2.0][..]));
        assert_eq!(points.ints("point"), Some(&[0, 1, 2][..]));
        assert!(
            text.lines().nth(1).unwrap().starts_with("0,single,1,"),
            "{text}"
        );
        std::fs::remove_file(dir.join("points.parquet")).unwrap();
        let e = read_points(&dir).unwrap_err().to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(
            e.contains("points.csv") && e.contains("no points table"),
            "{e}"
        );
        assert!(read_manifest(Path::new("/nonexistent")).is_err());
    }
}
