//! The sweep's CSV: a header, one row per sample; rows read back (to resume a sweep), and shards
//! merged back into one.

use std::path::{Path, PathBuf};

use quadsim_world::VariationRange;

use super::sample::{METRIC_NAMES, SampleResult};
use crate::ExperimentError;

/// The CSV's header for a sweep over `vary`.
pub(super) fn header(vary: &[VariationRange]) -> Vec<String> {
    let mut header = vec!["sample".to_string()];
    header.extend(vary.iter().map(|v| v.variation.key().to_string()));
    header.extend(
        ["outcome", "collision", "funnel_violation_steps"]
            .iter()
            .map(|s| s.to_string()),
    );
    header.extend(METRIC_NAMES.iter().map(|s| s.to_string()));
    header.push("max_position_error_m".into());
    header
}

/// One sample's row (numbers in Rust's shortest round-trip form, so a row read back and written
/// again is the same text).
pub(super) fn row(r: &SampleResult) -> Vec<String> {
    let mut row = vec![r.index.to_string()];
    row.extend(r.values.iter().map(|x| format!("{x:?}")));
    row.push(r.outcome.clone());
    row.push(r.collision.to_string());
    row.push(r.funnel_violation_steps.to_string());
    row.extend(r.metrics.iter().map(|x| format!("{x:?}")));
    row.push(format!("{:?}", r.max_error_m));
    row
}

/// The sweep's CSV: a header, then one row per sample in the order given (fields quoted where
/// they need it, so an outcome message with commas, quotes or line breaks stays one field).
pub fn csv_text(vary: &[VariationRange], results: &[SampleResult]) -> String {
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(header(vary)).expect("writing to memory");
    for r in results {
        out.write_record(row(r)).expect("writing to memory");
    }
    String::from_utf8(out.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

/// The complete rows of a sweep's CSV at `path` (a row cut short by a killed sweep is left out:
/// it is flown again), checked against the header of a sweep over `vary`.
pub(super) fn read_rows(
    path: &Path,
    vary: &[VariationRange],
) -> Result<Vec<SampleResult>, ExperimentError> {
    let bad = |message: String| ExperimentError::Input {
        path: path.to_path_buf(),
        message,
    };
    let mut text = std::fs::read(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    // Rows are written whole and flushed one by one: only the last can be cut short.
    if let Some(end) = text.iter().rposition(|&b| b == b'\n') {
        text.truncate(end + 1);
    } else {
        text.clear();
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_slice());
    let mut records = reader.records();
    let expected = header(vary);
    match records.next() {
        None => return Ok(Vec::new()),
        Some(h) => {
            let h = h.map_err(|e| bad(format!("not a sweep CSV: {e}")))?;
            if h.iter().ne(expected.iter().map(String::as_str)) {
                return Err(bad(format!(
                    "its header is not this sweep's (allowed: the CSV of the same --vary keys): {}",
                    h.iter().collect::<Vec<_>>().join(",")
                )));
            }
        }
    }
    let mut rows = Vec::new();
    for record in records {
        let Ok(record) = record else {
            // A quoted field cut short: the rest of the file is that row.
            break;
        };
        if record.len() != expected.len() {
            break;
        }
        rows.push(parse_row(&record, vary.len()).map_err(bad)?);
    }
    Ok(rows)
}

/// A row back into its [`SampleResult`].
fn parse_row(record: &csv::StringRecord, keys: usize) -> Result<SampleResult, String> {
    let field = |i: usize| record.get(i).unwrap_or("");
    let number = |i: usize| {
        field(i)
            .parse::<f64>()
            .map_err(|_| format!("row {:?}: field {} is not a number", field(0), i + 1))
    };
    let whole = |i: usize| {
        field(i)
            .parse::<u64>()
            .map_err(|_| format!("row {:?}: field {} is not a whole number", field(0), i + 1))
    };
    let index = whole(0)?;
    let values = (1..=keys).map(number).collect::<Result<Vec<_>, _>>()?;
    let at = keys + 1;
    let collision = match field(at + 1) {
        "true" => true,
        "false" => false,
        other => {
            return Err(format!(
                "row {index}: collision {other:?}: allowed: true, false"
            ));
        }
    };
    let mut metrics = [0.0; 8];
    for (j, m) in metrics.iter_mut().enumerate() {
        *m = number(at + 3 + j)?;
    }
    Ok(SampleResult {
        index,
        values,
        outcome: field(at).to_string(),
        collision,
        funnel_violation_steps: whole(at + 2)?,
        metrics,
        max_error_m: number(at + 11)?,
    })
}

/// The rows a partial sweep CSV at `path` already holds, to resume it from another front end
/// (Python's Ray sweep): their CSV text, header included, and their sample indices. A file that
/// does not exist holds none.
///
/// # Errors
/// [`ExperimentError::Input`] for a file that is not a CSV of a sweep over `vary`.
pub fn resumable(
    path: &Path,
    vary: &[VariationRange],
) -> Result<(String, Vec<u64>), ExperimentError> {
    if !path.exists() {
        return Ok((csv_text(vary, &[]), Vec::new()));
    }
    let rows = read_rows(path, vary)?;
    let indices = rows.iter().map(|r| r.index).collect();
    Ok((csv_text(vary, &rows), indices))
}

/// Sweep CSV texts — a sweep's shards, a partial file resumed — merged into the CSV the
/// unsharded sweep writes: one header, the rows in sample order. Each text is named by its
/// path in errors; `merged` names the result (where a sample found in two texts is reported).
///
/// # Errors
/// [`ExperimentError::Input`] for a text that is not a sweep CSV, headers that differ, or a
/// sample in two texts.
pub fn merge_texts(texts: &[(PathBuf, String)], merged: &Path) -> Result<String, ExperimentError> {
    let mut header: Option<csv::StringRecord> = None;
    let mut rows: Vec<(u64, csv::StringRecord)> = Vec::new();
    for (path, text) in texts {
        let bad = |message: String| ExperimentError::Input {
            path: path.clone(),
            message,
        };
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let h = reader
            .headers()
            .map_err(|e| bad(format!("not a sweep CSV: {e}")))?
            .clone();
        match &header {
            None => header = Some(h),
            Some(first) if *first != h => {
                return Err(bad(format!(
                    "its header differs from {}'s: not shards of one sweep",
                    texts[0].0.display()
                )));
            }
            Some(_) => {}
        }
        for record in reader.records() {
            let record = record.map_err(|e| bad(format!("not a sweep CSV: {e}")))?;
            let index: u64 = record
                .get(0)
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| bad("a row without a sample index".into()))?;
            rows.push((index, record));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(ExperimentError::Input {
            path: merged.to_path_buf(),
            message: format!("sample {} appears twice: overlapping shards", w[0].0),
        });
    }
    let mut out = csv::Writer::from_writer(Vec::new());
    if let Some(h) = &header {
        out.write_record(h).expect("writing to memory");
    }
    for (_, r) in &rows {
        out.write_record(r).expect("writing to memory");
    }
    Ok(String::from_utf8(out.into_inner().expect("writing to memory")).expect("UTF-8 fields"))
}

/// Combines the CSVs of the shards of one sweep into the CSV the unsharded sweep writes, at
/// `output` ([`merge_texts`] of the files).
///
/// # Errors
/// [`ExperimentError::Input`] for a file that cannot be read or is not a sweep CSV, headers that
/// differ, or a sample in two shards; [`ExperimentError::Write`] when `output` cannot be written.
pub fn merge(inputs: &[PathBuf], output: &Path) -> Result<(), ExperimentError> {
    let texts = inputs
        .iter()
        .map(|path| {
            std::fs::read_to_string(path)
                .map(|text| (path.clone(), text))
                .map_err(|e| ExperimentError::Input {
                    path: path.clone(),
                    message: format!("cannot read it: {e}"),
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let merged = merge_texts(&texts, output)?;
    std::fs::write(output, merged)
        .map_err(|e| ExperimentError::write(format!("writing {}", output.display()), e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(index: u64, outcome: &str) -> SampleResult {
        SampleResult {
            index,
            values: vec![0.25],
            outcome: outcome.into(),
            collision: index % 2 == 1,
            funnel_violation_steps: index,
            metrics: [f64::NAN, 1.0, 1e-7, f64::INFINITY, -0.5, 3.25, 7.0, 0.1],
            max_error_m: 1.5,
        }
    }

    fn dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("quadsim-csv-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn an_outcome_with_commas_quotes_and_line_breaks_round_trips_through_the_csv_and_a_merge() {
        let vary: Vec<VariationRange> = vec!["wind.x=0..1".parse().unwrap()];
        let message = "refused: initial.position = [1, 2, 3]: \"funnel y\"\nsecond line";
        let text = csv_text(&vary, &[result(0, message), result(1, "completed")]);
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), 2);
        assert_eq!(&rows[0][2], message);
        assert_eq!(rows[0].len(), reader.headers().unwrap().len());
        // Shards merged back: the same text, message included.
        let dir = dir("merge");
        let (a, b, merged) = (dir.join("a.csv"), dir.join("b.csv"), dir.join("m.csv"));
        std::fs::write(&a, csv_text(&vary, &[result(1, "completed")])).unwrap();
        std::fs::write(&b, csv_text(&vary, &[result(0, message)])).unwrap();
        merge(&[a, b], &merged).unwrap();
        assert_eq!(std::fs::read_to_string(&merged).unwrap(), text);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn rows_read_back_are_the_rows_written_and_a_row_cut_short_is_left_out() {
        let vary: Vec<VariationRange> = vec!["wind.x=0..1".parse().unwrap()];
        let rows = [result(3, "completed"), result(0, "a \"quoted\",\nmessage")];
        let text = csv_text(&vary, &rows);
        let dir = dir("read");
        let path = dir.join("s.csv");
        std::fs::write(&path, &text).unwrap();
        // NaN is not equal to itself: compare the rows' text.
        assert_eq!(csv_text(&vary, &read_rows(&path, &vary).unwrap()), text);
        // Cut anywhere inside the last row: only the first comes back.
        let first = csv_text(&vary, &rows[..1]);
        for cut in first.len()..text.len() {
            std::fs::write(&path, &text[..cut]).unwrap();
            let back = read_rows(&path, &vary).unwrap();
            assert_eq!(csv_text(&vary, &back), first, "cut at {cut}");
        }
        // Another sweep's CSV is refused, naming the file.
        let other: Vec<VariationRange> = vec!["wind.y=0..1".parse().unwrap()];
        std::fs::write(&path, &text).unwrap();
        let e = read_rows(&path, &other).unwrap_err().to_string();
        assert!(e.contains("s.csv") && e.contains("header"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
