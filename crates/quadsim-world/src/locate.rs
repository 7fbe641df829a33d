//! Finds the line of a dotted key (`run.physics_rate_hz`, `obstacles[3].radius`) in world-file
//! text, so that errors found after parsing still point at the line to fix.

/// One step of a dotted key: a name and, for arrays of tables, an index.
fn segments(field: &str) -> Vec<(&str, Option<usize>)> {
    field
        .split('.')
        .map(|s| match s.split_once('[') {
            Some((name, rest)) => (name, rest.trim_end_matches(']').parse().ok()),
            None => (s, None),
        })
        .collect()
}

/// The table header a line opens (`[run]` → `run`, `[[obstacles]]` → `obstacles`), if any.
fn header(line: &str) -> Option<(&str, bool)> {
    let t = line.trim();
    let t = t.split('#').next().unwrap_or("").trim();
    if let Some(inner) = t.strip_prefix("[[").and_then(|s| s.strip_suffix("]]")) {
        Some((inner.trim(), true))
    } else {
        t.strip_prefix('[')
            .and_then(|s| s.strip_suffix(']'))
            .map(|s| (s.trim(), false))
    }
}

fn assigns(line: &str, key: &str) -> bool {
    let t = line.trim_start();
    t.strip_prefix(key)
        .is_some_and(|rest| rest.trim_start().starts_with('='))
}

/// The 1-based line where `field` is written, or where its table starts; `None` if neither is
/// found (a key left to its default, say).
pub(crate) fn line_of(text: &str, field: &str) -> Option<usize> {
    let segs = segments(field);
    let (table, index, key) = match segs.as_slice() {
        [] => return None,
        // A top-level key, or a whole table (`trajectory`).
        [(key, _)] => {
            return text.lines().enumerate().find_map(|(n, line)| {
                (assigns(line, key) || header(line).is_some_and(|(name, _)| name == *key))
                    .then_some(n + 1)
            });
        }
        [(table, index), (key, _), ..] => (*table, *index, Some(*key)),
    };
    let mut current: Option<&str> = Some("");
    let mut occurrence: usize = 0;
    let mut table_line = None;
    for (n, line) in text.lines().enumerate() {
        if let Some((name, is_array)) = header(line) {
            current = None;
            if name == table {
                if is_array {
                    if index == Some(occurrence) {
                        current = Some(name);
                        table_line = Some(n + 1);
                    }
                    occurrence += 1;
                } else {
                    current = Some(name);
                    table_line = Some(n + 1);
                }
            }
            continue;
        }
        if current == Some(table)
            && let Some(k) = key
            && assigns(line, k)
        {
            return Some(n + 1);
        }
    }
    table_line
}

/// Given a parse error reported at a table header (`line`, 1-based), the line inside that table
/// (or, for an array of tables, any of its tables) that the error is about: the key of an "unknown field `k`", the value of an "invalid type:
/// string "v"" (or integer, float, boolean). `None` when the error is not at a header or nothing
/// better is found.
pub(crate) fn refine(text: &str, line: usize, message: &str) -> Option<usize> {
    let lines: Vec<&str> = text.lines().collect();
    let (table, _) = header(lines.get(line.checked_sub(1)?)?)?;
    let between = |m: &str, open: &str, close: char| -> Option<String> {
        let start = m.find(open)? + open.len();
        let end = m[start..].find(close)? + start;
        Some(m[start..end].to_string())
    };
    let matches: Box<dyn Fn(&str) -> bool> =
        if let Some(key) = between(message, "unknown field `", '`') {
            // The key opens the line, or sits in an inline table (`gyroscope = { k = 1 }`).
            let inline = [format!("{{ {key} ="), format!(", {key} =")];
            Box::new(move |l: &str| assigns(l, &key) || inline.iter().any(|p| l.contains(p)))
        } else if let Some(v) = between(message, "invalid type: string \"", '"') {
            let quoted = format!("\"{v}\"");
            Box::new(move |l: &str| {
                l.split_once('=')
                    .is_some_and(|(_, r)| r.trim_start().starts_with(&quoted))
            })
        } else if let Some(v) = [
            "invalid type: integer `",
            "invalid type: floating point `",
            "invalid type: boolean `",
        ]
        .iter()
        .find_map(|p| between(message, p, '`'))
        {
            Box::new(move |l: &str| {
                l.split_once('=')
                    .is_some_and(|(_, r)| r.split('#').next().unwrap_or("").trim() == v)
            })
        } else {
            return None;
        };
    lines
        .iter()
        .enumerate()
        .skip(line)
        // An array of tables is reported at its first header: search all its tables.
        .take_while(|(_, l)| header(l).is_none_or(|(name, _)| name == table))
        .find(|(_, l)| matches(l))
        .map(|(n, _)| n + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"w\"\n[run]\nduration_s = 3\n\n[[obstacles]]\ntype = \"box\"\n\n[[obstacles]]\ntype = \"sphere\"\nradius = -1\n";

    #[test]
    fn finds_keys_in_tables_and_arrays_of_tables() {
        assert_eq!(line_of(TEXT, "name"), Some(1));
        assert_eq!(line_of(TEXT, "run.duration_s"), Some(3));
        assert_eq!(line_of(TEXT, "obstacles[1].radius"), Some(10));
        assert_eq!(line_of(TEXT, "obstacles[0].radius"), Some(5));
        assert_eq!(line_of(TEXT, "bounds.min"), None);
    }

    #[test]
    fn refines_errors_reported_at_a_table_header() {
        let text = "[[obstacles]]\ntype = \"box\"\nsise = [1, 2, 3]\nname = 5\nxyz = \"here\"\nnoise = { a = 1, rnage = 2 }\n";
        assert_eq!(
            refine(text, 1, "unknown field `sise`, expected one of"),
            Some(3)
        );
        assert_eq!(
            refine(text, 1, "invalid type: integer `5`, expected a string"),
            Some(4)
        );
        assert_eq!(
            refine(text, 1, "invalid type: string \"here\", expected an array"),
            Some(5)
        );
        assert_eq!(refine(text, 1, "unknown field `rnage`, expected"), Some(6));
        assert_eq!(refine(text, 2, "unknown field `sise`"), None);
    }
}
