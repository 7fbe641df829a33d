//! The sweep's CSV: written one row per sample, and shards merged back into one.

use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use quadsim_world::VariationRange;

use super::sample::{METRIC_NAMES, SampleResult};
use crate::Failure;

/// The sweep's CSV: a header, then one row per sample (fields quoted where they need it, so an
/// outcome message with commas, quotes or line breaks stays one field).
pub(super) fn csv_text(vary: &[VariationRange], results: &[SampleResult]) -> String {
    let mut header = vec!["sample".to_string()];
    header.extend(vary.iter().map(|v| v.variation.key().to_string()));
    header.extend(
        ["outcome", "collision", "funnel_violation_steps"]
            .iter()
            .map(|s| s.to_string()),
    );
    header.extend(METRIC_NAMES.iter().map(|s| s.to_string()));
    header.push("max_position_error_m".into());
    let mut out = csv::Writer::from_writer(Vec::new());
    out.write_record(&header).expect("writing to memory");
    for r in results {
        let mut row = vec![r.index.to_string()];
        row.extend(r.values.iter().map(|x| format!("{x:?}")));
        row.push(r.outcome.clone());
        row.push(r.collision.to_string());
        row.push(r.funnel_violation_steps.to_string());
        row.extend(r.metrics.iter().map(|x| format!("{x:?}")));
        row.push(format!("{:?}", r.max_error_m));
        out.write_record(&row).expect("writing to memory");
    }
    String::from_utf8(out.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

pub(super) fn merge(inputs: &[PathBuf], output: &Path) -> Result<(), Failure> {
    let mut header: Option<csv::StringRecord> = None;
    let mut rows: Vec<(u64, csv::StringRecord)> = Vec::new();
    for path in inputs {
        let bad = |what: String| Failure::bad_input(anyhow!("{}: {what}", path.display()));
        let mut reader = csv::Reader::from_path(path)
            .with_context(|| format!("reading {}", path.display()))
            .map_err(Failure::bad_input)?;
        let h = reader
            .headers()
            .map_err(|e| bad(format!("not a sweep CSV: {e}")))?
            .clone();
        match &header {
            None => header = Some(h),
            Some(first) if *first != h => {
                return Err(bad(format!(
                    "its header differs from {}'s: not shards of one sweep",
                    inputs[0].display()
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
        return Err(Failure::bad_input(anyhow!(
            "sample {} appears twice: overlapping shards",
            w[0].0
        )));
    }
    let write = || -> Result<(), csv::Error> {
        let mut out = csv::Writer::from_path(output)?;
        if let Some(h) = &header {
            out.write_record(h)?;
        }
        for (_, r) in &rows {
            out.write_record(r)?;
        }
        out.flush()?;
        Ok(())
    };
    write().with_context(|| format!("writing {}", output.display()))?;
    println!("{}", output.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_outcome_with_commas_quotes_and_line_breaks_round_trips_through_the_csv_and_a_merge() {
        let vary: Vec<VariationRange> = vec!["wind.x=0..1".parse().unwrap()];
        let message = "refused: initial.position = [1, 2, 3]: \"funnel y\"\nsecond line";
        let result = |index: u64, outcome: &str| SampleResult {
            index,
            values: vec![0.25],
            outcome: outcome.into(),
            collision: false,
            funnel_violation_steps: 0,
            metrics: [f64::NAN; 8],
            max_error_m: 1.5,
        };
        let text = csv_text(&vary, &[result(0, message), result(1, "completed")]);
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), 2);
        assert_eq!(&rows[0][2], message);
        assert_eq!(rows[0].len(), reader.headers().unwrap().len());
        // Shards merged back: the same text, message included.
        let dir = std::env::temp_dir().join(format!("quadsim-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b, merged) = (dir.join("a.csv"), dir.join("b.csv"), dir.join("m.csv"));
        std::fs::write(&a, csv_text(&vary, &[result(1, "completed")])).unwrap();
        std::fs::write(&b, csv_text(&vary, &[result(0, message)])).unwrap();
        merge(&[a, b], &merged).unwrap();
        assert_eq!(std::fs::read_to_string(&merged).unwrap(), text);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
