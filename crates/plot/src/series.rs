//! A loaded run: the columns of `simulation.csv`, by name.

use crate::Error;
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

/// One column's values.
#[derive(Debug, Clone, PartialEq)]
enum Column {
    /// A numeric column, in the unit its name ends with.
    Number(Vec<f64>),
    /// A `legL_phase` column: `true` where the leg swings.
    Swing(Vec<bool>),
}

/// A simulated run read from `simulation.csv` (the format `tripod simulate`
/// writes): one value per sample for every column, accessed by the column's
/// name.
///
/// Every column is numeric except those whose names end in `_phase`, which
/// hold `swing` or `support`. Every number is finite and the time column
/// `t_s` never decreases (checked on load).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    source: String,
    names: Vec<String>,
    index: HashMap<String, usize>,
    columns: Vec<Column>,
    len: usize,
}

impl Series {
    /// Reads the CSV file at `path`.
    ///
    /// Fails with [`Error::Read`] when the file cannot be read, and as
    /// [`Series::from_reader`] on its content; every error names the file.
    pub fn from_path(path: &Path) -> Result<Self, Error> {
        let file = path.display().to_string();
        let f = std::fs::File::open(path).map_err(|source| Error::Read {
            file: file.clone(),
            source,
        })?;
        Self::from_reader(&file, std::io::BufReader::new(f))
    }

    /// Reads CSV text from `reader`; `source` names it in messages.
    ///
    /// Fails when the header is missing or repeats a name ([`Error::Csv`]),
    /// a row has the wrong number of fields ([`Error::Csv`]), a value is not
    /// a finite number, not `swing`/`support` in a `_phase` column, or time
    /// goes backwards ([`Error::Value`], naming the line, the data row and
    /// the column), or there are no rows ([`Error::Empty`]).
    pub fn from_reader<R: Read>(source: &str, reader: R) -> Result<Self, Error> {
        let file = source.to_string();
        let csv_err = |e: csv::Error| {
            let line = e.position().map_or(0, |p| p.line());
            let message = match e.kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => {
                    format!("the row has {len} fields but the header has {expected_len}")
                }
                csv::ErrorKind::Utf8 { .. } => "the text is not UTF-8".to_string(),
                _ => e.to_string(),
            };
            Error::Csv {
                file: file.clone(),
                line,
                message,
            }
        };
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(reader);
        let header = rdr.headers().map_err(csv_err)?.clone();
        if header.is_empty() || header.iter().all(|h| h.trim().is_empty()) {
            return Err(Error::Csv {
                file,
                line: 1,
                message: "the header is empty".into(),
            });
        }
        let names: Vec<String> = header.iter().map(|h| h.trim().to_string()).collect();
        let mut index = HashMap::with_capacity(names.len());
        for (k, n) in names.iter().enumerate() {
            if index.insert(n.clone(), k).is_some() {
                return Err(Error::Csv {
                    file,
                    line: 1,
                    message: format!("the header names column {n} twice"),
                });
            }
        }
        let mut columns: Vec<Column> = names
            .iter()
            .map(|n| {
                if n.ends_with("_phase") {
                    Column::Swing(Vec::new())
                } else {
                    Column::Number(Vec::new())
                }
            })
            .collect();
        let t_col = index.get("t_s").copied();
        let mut last_t = f64::NEG_INFINITY;
        let mut record = csv::StringRecord::new();
        let mut row = 0usize;
        while rdr.read_record(&mut record).map_err(csv_err)? {
            row += 1;
            let line = record.position().map_or(row as u64 + 1, |p| p.line());
            let bad = |column: &str, message: String| Error::Value {
                file: file.clone(),
                line,
                row,
                column: column.to_string(),
                message,
            };
            for (k, field) in record.iter().enumerate() {
                let field = field.trim();
                match &mut columns[k] {
                    Column::Number(v) => {
                        let x: f64 = field
                            .parse()
                            .map_err(|_| bad(&names[k], format!("{field:?} is not a number")))?;
                        if !x.is_finite() {
                            return Err(bad(&names[k], format!("{field} is not a finite number")));
                        }
                        if Some(k) == t_col {
                            if x < last_t {
                                return Err(bad(
                                    &names[k],
                                    format!("time goes backwards ({x} s after {last_t} s)"),
                                ));
                            }
                            last_t = x;
                        }
                        v.push(x);
                    }
                    Column::Swing(v) => v.push(match field {
                        "swing" => true,
                        "support" => false,
                        _ => {
                            return Err(bad(
                                &names[k],
                                format!("{field:?} is neither swing nor support"),
                            ));
                        }
                    }),
                }
            }
        }
        if row == 0 {
            return Err(Error::Empty { file });
        }
        Ok(Self {
            source: file,
            names,
            index,
            columns,
            len: row,
        })
    }

    /// Builds a series from named numeric columns and `(leg, swing)` phase
    /// columns, e.g. from an in-process run; `source` names it in messages.
    ///
    /// Fails with [`Error::Csv`] when the columns differ in length or a name
    /// repeats, [`Error::Value`] on a non-finite number, [`Error::Empty`]
    /// when there are no samples.
    pub fn from_columns(
        source: &str,
        numbers: Vec<(String, Vec<f64>)>,
        phases: Vec<(String, Vec<bool>)>,
    ) -> Result<Self, Error> {
        let file = source.to_string();
        let len = numbers
            .first()
            .map(|c| c.1.len())
            .or(phases.first().map(|c| c.1.len()))
            .unwrap_or(0);
        if len == 0 {
            return Err(Error::Empty { file });
        }
        let mut names = Vec::new();
        let mut columns = Vec::new();
        let mut index = HashMap::new();
        for (n, v) in numbers {
            if let Some(row) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::Value {
                    file,
                    line: row as u64 + 2,
                    row: row + 1,
                    column: n,
                    message: format!("{} is not a finite number", v[row]),
                });
            }
            names.push(n);
            columns.push(Column::Number(v));
        }
        for (n, v) in phases {
            names.push(n);
            columns.push(Column::Swing(v));
        }
        for (k, n) in names.iter().enumerate() {
            let l = match &columns[k] {
                Column::Number(v) => v.len(),
                Column::Swing(v) => v.len(),
            };
            if l != len {
                return Err(Error::Csv {
                    file,
                    line: 0,
                    message: format!("column {n} has {l} values, not {len}"),
                });
            }
            if index.insert(n.clone(), k).is_some() {
                return Err(Error::Csv {
                    file,
                    line: 0,
                    message: format!("column {n} is given twice"),
                });
            }
        }
        Ok(Self {
            source: file,
            names,
            index,
            columns,
            len,
        })
    }

    /// Where the series came from (a path, as given), for messages.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The number of samples (data rows).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no samples (never, for a loaded series).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The column names, in file order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    /// The numeric column `name`, if there is one.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        match self.index.get(name).map(|&k| &self.columns[k]) {
            Some(Column::Number(v)) => Some(v),
            _ => None,
        }
    }

    /// The numeric column `name`; [`Error::MissingColumn`] naming the file
    /// and the column when there is none.
    pub fn require(&self, name: &str) -> Result<&[f64], Error> {
        self.column(name).ok_or_else(|| Error::MissingColumn {
            file: self.source.clone(),
            column: name.to_string(),
        })
    }

    /// Time of each sample, s (column `t_s`).
    pub fn time(&self) -> Result<&[f64], Error> {
        self.require("t_s")
    }

    /// Where leg `leg` (1-based) swings, per sample (column `legL_phase`);
    /// [`Error::MissingColumn`] when there is no such column.
    pub fn swing(&self, leg: usize) -> Result<&[bool], Error> {
        let name = format!("leg{leg}_phase");
        match self.index.get(&name).map(|&k| &self.columns[k]) {
            Some(Column::Swing(v)) => Ok(v),
            _ => Err(Error::MissingColumn {
                file: self.source.clone(),
                column: name,
            }),
        }
    }

    /// The time span of the run, last sample minus first, s.
    pub fn duration(&self) -> Result<f64, Error> {
        let t = self.time()?;
        Ok(t[t.len() - 1] - t[0])
    }

    /// The index of the last sample at or before time `t` (the first sample
    /// for `t` before the run).
    pub fn index_at(&self, t: f64) -> Result<usize, Error> {
        let ts = self.time()?;
        Ok(ts.partition_point(|&x| x <= t).saturating_sub(1))
    }

    /// The swing intervals of leg `leg` (1-based), `(start, end)` in s: from
    /// the first swing sample to the next support sample (or the last sample).
    pub fn swing_intervals(&self, leg: usize) -> Result<Vec<(f64, f64)>, Error> {
        let t = self.time()?;
        let sw = self.swing(leg)?;
        let mut out = Vec::new();
        let mut start = None;
        for (k, &s) in sw.iter().enumerate() {
            match (s, start) {
                (true, None) => start = Some(t[k]),
                (false, Some(t0)) => {
                    out.push((t0, t[k]));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(t0) = start {
            out.push((t0, t[t.len() - 1]));
        }
        Ok(out)
    }
}

/// The columns `tripod simulate` writes, in order, with units in the names:
/// the format this crate reads. The app writes its CSV with these names
/// (`tripod::columns` is this function).
pub fn simulation_columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "t_s",
        "cycle",
        "stage",
        "swing_leg",
        "body_x_m",
        "body_y_m",
        "body_z_m",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for l in 1..=3 {
        for name in [
            "phase",
            "q1_rad",
            "q2_rad",
            "qd1_rad_s",
            "qd2_rad_s",
            "qdd1_rad_s2",
            "qdd2_rad_s2",
            "foot_x_m",
            "foot_y_m",
            "foot_z_m",
            "foot_rel_x_m",
            "foot_rel_y_m",
            "slide_m",
        ] {
            c.push(format!("leg{l}_{name}"));
        }
        for j in 1..=2 {
            for comp in crate::COMPONENTS {
                c.push(format!("leg{l}_tau{j}_{}_Nm", comp.column));
            }
        }
        c.push(format!("leg{l}_force_x_N"));
        c.push(format!("leg{l}_force_y_N"));
    }
    c
}

/// Checks that every column this crate draws is in `series`.
pub(crate) fn check_columns(series: &Series) -> Result<(), Error> {
    for name in simulation_columns() {
        if name.ends_with("_phase") {
            let leg: usize = name[3..4].parse().unwrap_or(1);
            series.swing(leg)?;
        } else {
            series.require(&name)?;
        }
    }
    Ok(())
}
