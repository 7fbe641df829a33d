//! A table printed as aligned text or as Markdown.

/// A header and rows of cells; the first `label_columns` columns are labels (left-aligned), the
/// others numbers (right-aligned).
pub(crate) struct TextTable {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    pub label_columns: usize,
}

impl TextTable {
    /// The table as Markdown.
    pub(crate) fn markdown(&self) -> String {
        let mut out = format!("| {} |\n", self.header.join(" | "));
        out.push_str(&format!("|{}\n", "---|".repeat(self.header.len())));
        for r in &self.rows {
            out.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        out
    }

    /// The table as text, each column as wide as its widest cell, two spaces apart.
    pub(crate) fn aligned(&self) -> String {
        let widths: Vec<usize> = (0..self.header.len())
            .map(|c| {
                self.rows
                    .iter()
                    .filter_map(|r| r.get(c))
                    .chain(std::iter::once(&self.header[c]))
                    .map(|cell| cell.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            let cells: Vec<String> = cells
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(i, (c, w))| {
                    if i < self.label_columns {
                        format!("{c:<w$}")
                    } else {
                        format!("{c:>w$}")
                    }
                })
                .collect();
            format!("{}\n", cells.join("  ").trim_end())
        };
        let mut out = line(&self.header);
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::TextTable;

    fn table() -> TextTable {
        let s = |v: &[&str]| v.iter().map(|c| c.to_string()).collect::<Vec<_>>();
        TextTable {
            header: s(&["metric", "axis", "funnel"]),
            rows: vec![s(&["t (s)", "e_x", "1.678"]), s(&["std", "e_y", "0.02"])],
            label_columns: 2,
        }
    }

    #[test]
    fn aligned_columns_and_markdown() {
        assert_eq!(
            table().aligned(),
            "metric  axis  funnel\nt (s)   e_x    1.678\nstd     e_y     0.02\n"
        );
        assert_eq!(
            table().markdown(),
            "| metric | axis | funnel |\n|---|---|---|\n| t (s) | e_x | 1.678 |\n| std | e_y | 0.02 |\n"
        );
    }
}
