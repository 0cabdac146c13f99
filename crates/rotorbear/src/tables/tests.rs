use super::*;
use std::path::Path;

/// A table `t` of these columns.
fn schema(columns: &[(&str, ColumnType)]) -> TableSchema {
    TableSchema::new("t", columns)
}

/// [`csv_to_parquet`] of CSV text, through a file `t.csv` beside `out`.
fn csv_text_to_parquet(schema: &TableSchema, csv: &[u8], out: &Path) -> crate::Result<()> {
    let path = out.with_file_name("t.csv");
    std::fs::write(&path, csv).unwrap();
    csv_to_parquet(schema, &path, out)
}

#[test]
fn push_float_appends_what_float_gives() {
    for v in [
        0.1 + 0.2,
        -0.0,
        0.0,
        5e-324,
        f64::MAX,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        1.0,
        -123456.789,
    ] {
        let mut out = String::from("a,");
        push_float(&mut out, v);
        assert_eq!(out, format!("a,{}", float(v)), "{v:?}");
    }
}

/// Parquet cells read back are the CSV's cells: ints, shortest round-trip floats (awkward
/// ones included), nulls as empty, quoted text unquoted.
#[test]
fn the_column_readers_give_the_record_apis_cells_over_row_groups_and_nulls() {
    // the reference: parquet's row-by-row record API, as the tables were first read
    fn record_rows(path: &Path) -> Vec<Vec<Cell>> {
        use ::parquet::file::reader::FileReader;
        use ::parquet::record::Field;
        let (reader, _) = open_parquet(path).unwrap();
        reader
            .get_row_iter(None)
            .unwrap()
            .map(|row| {
                row.unwrap()
                    .into_columns()
                    .into_iter()
                    .map(|(_, field)| match field {
                        Field::Null => Cell::Null,
                        Field::Long(v) => Cell::Int(v),
                        Field::Double(v) => Cell::Float(v),
                        Field::Str(v) => Cell::Text(v),
                        other => panic!("{other:?}"),
                    })
                    .collect()
            })
            .collect()
    }
    let schema = schema(&[
        ("point", ColumnType::Int),
        ("x", ColumnType::Float),
        ("label", ColumnType::Text),
        ("y", ColumnType::Float),
    ]);
    // 70 000 rows: two row groups (65 536 rows each at most); empty floats are nulls
    let mut csv = schema.header() + "\n";
    for i in 0..70_000u64 {
        let x = if i % 7 == 3 {
            String::new()
        } else {
            float(i as f64 / 3.0)
        };
        let y = if i % 11 == 0 {
            String::new()
        } else {
            float(-(i as f64).sqrt())
        };
        let label = if i % 5 == 0 {
            quote("a, \"b\"")
        } else {
            format!("p{i}")
        };
        csv.push_str(&format!("{i},{x},{label},{y}\n"));
    }
    let dir = std::env::temp_dir().join(format!("rotorbear-columns-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("t.parquet");
    csv_text_to_parquet(&schema, csv.as_bytes(), &out).unwrap();
    let (header, rows) = read_parquet_rows(&out).unwrap();
    let reference = record_rows(&out);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(header, ["point", "x", "label", "y"]);
    assert_eq!(rows.len(), 70_000);
    assert_eq!(reference.len(), rows.len());
    let mut nulls = 0;
    for (i, (a, b)) in rows.iter().zip(&reference).enumerate() {
        assert_eq!(a.len(), 4, "row {i}");
        for (x, y) in a.iter().zip(b) {
            let same = match (x, y) {
                (Cell::Float(p), Cell::Float(q)) => p.to_bits() == q.to_bits(),
                (Cell::Null, Cell::Null) => {
                    nulls += 1;
                    true
                }
                _ => x == y,
            };
            assert!(same, "row {i}: {x:?} vs {y:?}");
        }
    }
    assert_eq!(nulls, 10_000 + 6_364, "the empty cells");
}

/// Lines end as `BufRead::lines` ends them: "\n" or "\r\n", the last one possibly
/// without either; a row with the wrong number of cells is an error naming the table.
#[test]
fn rows_end_at_lf_or_crlf_and_the_last_needs_neither() {
    let schema = schema(&[
        ("point", ColumnType::Int),
        ("x", ColumnType::Float),
        ("label", ColumnType::Text),
    ]);
    let dir = std::env::temp_dir().join(format!("rotorbear-ends-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("t.parquet");
    let csv = "point,x,label\r\n0,1.5,a\r\n1,,b\n2,-0.25,c";
    csv_text_to_parquet(&schema, csv.as_bytes(), &out).unwrap();
    let (header, rows) = read_parquet_rows(&out).unwrap();
    assert_eq!(header, ["point", "x", "label"]);
    let t = |s: &str| Cell::Text(s.into());
    assert_eq!(
        rows,
        vec![
            vec![Cell::Int(0), Cell::Float(1.5), t("a")],
            vec![Cell::Int(1), Cell::Null, t("b")],
            vec![Cell::Int(2), Cell::Float(-0.25), t("c")],
        ]
    );
    let bad = "point,x,label\n0,1.5\n";
    let e = csv_text_to_parquet(&schema, bad.as_bytes(), &out)
        .unwrap_err()
        .to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        e.contains("t.csv") && e.contains("2 cells, the header 3"),
        "{e}"
    );
}

#[test]
fn parquet_cells_are_the_csv_cells() {
    let schema = schema(&[
        ("point", ColumnType::Int),
        ("label", ColumnType::Text),
        ("value", ColumnType::Float),
    ]);
    let values = [
        0.1 + 0.2,
        5e-324,
        -1.7976931348623157e308,
        f64::NAN,
        1.0 / 3.0,
        -0.0,
        f64::INFINITY,
    ];
    let mut csv = schema.header() + "\n";
    let mut expected = Vec::new();
    for (i, v) in values.iter().enumerate() {
        let label = if i == 2 { "a, \"b\"" } else { "plain" };
        csv.push_str(&format!("{i},{},{}\n", quote(label), float(*v)));
        expected.push(vec![i.to_string(), label.to_string(), float(*v)]);
    }
    let dir = std::env::temp_dir().join(format!("rotorbear-cells-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("t.parquet");
    csv_text_to_parquet(&schema, csv.as_bytes(), &out).unwrap();
    let (header, typed) = read_parquet_rows(&out).unwrap();
    // each cell as the CSV holds it
    let rows: Vec<Vec<String>> = typed
        .iter()
        .map(|row| row.iter().map(|c| c.text().into_owned()).collect())
        .collect();
    std::fs::remove_dir_all(&dir).unwrap();
    // the typed cells give what parsing their text gives, bit for bit
    for (row, cells) in rows.iter().zip(&typed) {
        assert_eq!(row[0].parse::<usize>().ok(), cells[0].index());
        assert_eq!(row[1], cells[1].text());
        let parsed: f64 = row[2].parse().unwrap_or(f64::NAN);
        let number = cells[2].number();
        assert!(parsed.to_bits() == number.to_bits() || (parsed.is_nan() && number.is_nan()));
        assert_eq!(
            row[0].parse::<f64>().unwrap().to_bits(),
            cells[0].number().to_bits()
        );
    }
    assert_eq!(header, ["point", "label", "value"]);
    assert_eq!(rows, expected);
    for (row, v) in rows.iter().zip(values) {
        let back: f64 = row[2].parse().unwrap_or(f64::NAN);
        assert!(back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()));
    }
}

/// Integral floats below 10¹⁵ are plain decimals, the rest the shortest scientific form; all
/// parse back to the same bits.
#[test]
fn floats_of_integer_value_are_plain_and_every_float_round_trips() {
    let cases = [
        (500.0, "500"),
        (15.0, "15"),
        (-3.0, "-3"),
        (0.0, "0"),
        (-0.0, "-0"),
        (999_999_999_999_999.0, "999999999999999"),
        (1e15, "1e15"),
        (2.5e16, "2.5e16"),
        (0.5, "5e-1"),
        (1.5e-5, "1.5e-5"),
        (500.25, "5.0025e2"),
        (f64::INFINITY, "inf"),
        (f64::NEG_INFINITY, "-inf"),
        (f64::NAN, ""),
    ];
    for (v, text) in cases {
        assert_eq!(float(v), text, "{v:?}");
        if !v.is_nan() {
            assert_eq!(text.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{v:?}");
        }
    }
    for i in 0..10_000u64 {
        let v = f64::from_bits(i.wrapping_mul(0x9e37_79b9_7f4a_7c15));
        if !v.is_nan() {
            assert_eq!(
                float(v).parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v:?}"
            );
        }
    }
}

/// A cell that is not of its column's type is an error naming the file, line and column,
/// where it used to become 0 or a null.
#[test]
fn a_bad_cell_is_an_error_naming_its_line_and_column() {
    let mut table = Table::new(schema(&[
        ("point", ColumnType::Int),
        ("x", ColumnType::Float),
    ]));
    table.append_csv("1,2.5", Path::new("t.csv"), 2).unwrap();
    table.append_csv("2,", Path::new("t.csv"), 3).unwrap();
    for (line, column) in [("1.5,2", "point"), ("3,abc", "x"), (",1", "point")] {
        let e = table
            .append_csv(line, Path::new("t.csv"), 4)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv") && e.contains("line 4") && e.contains(column),
            "{e}"
        );
    }
    assert_eq!(table.rows(), 2, "a bad row adds nothing");
    assert_eq!(table.ints("point"), Some(&[1, 2][..]));
    let x = table.floats("x").unwrap();
    assert_eq!(x[0], 2.5);
    assert!(x[1].is_nan());
}

/// A table written from memory and the same table converted from its CSV text are the same
/// Parquet bytes, and read back as that table.
#[test]
fn parquet_from_memory_is_parquet_from_the_csv() {
    let mut table = Table::new(schema(&[
        ("point", ColumnType::Int),
        ("label", ColumnType::Text),
        ("value", ColumnType::Float),
    ]));
    for i in 0..70_000i64 {
        let label = if i % 9 == 0 {
            "a, \"b\"".to_string()
        } else {
            format!("p{i}")
        };
        let value = if i % 13 == 0 {
            f64::NAN
        } else {
            (i as f64).sqrt() - 10.0
        };
        table.push_row([Cell::Int(i), Cell::Text(label), Cell::float(value)]);
    }
    let dir = std::env::temp_dir().join(format!("rotorbear-memory-pq-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("a.parquet"), dir.join("b.parquet"));
    write_parquet(&table, &a).unwrap();
    let csv = table.schema.header() + "\n" + &table.csv_rows();
    csv_text_to_parquet(&table.schema, csv.as_bytes(), &b).unwrap();
    let (bytes_a, bytes_b) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let back = read_parquet(&a).unwrap();
    let from_csv = Table::read_csv(table.schema.clone(), &dir.join("t.csv")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(bytes_a == bytes_b, "the two Parquet files differ");
    // NaN ≠ NaN: compare the CSV texts, which hold the nulls as empty cells
    assert_eq!(back.schema, table.schema);
    assert_eq!(back.csv_rows(), table.csv_rows());
    assert_eq!(from_csv.csv_rows(), table.csv_rows());
}
