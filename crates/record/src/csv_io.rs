//! `simulation.csv`: the one writer and the one reader.

use crate::{COMPONENTS, Error, LegSample, Sample, check_samples};
use std::io::{Read, Write};
use std::path::Path;
use tripod_geometry::{Real, Vec2, Vec3};

/// The fields of one leg, after `legL_`, in order; the torque columns
/// (`tauJ_{component}_Nm`) follow `slide_m`, then the force.
const LEG_FIELDS: [&str; 13] = [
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
];
const HEAD_FIELDS: [&str; 7] = [
    "t_s",
    "cycle",
    "stage",
    "swing_leg",
    "body_x_m",
    "body_y_m",
    "body_z_m",
];
/// Fields per leg: the 13 above, 2 joints x 6 torque parts, 2 force components.
const PER_LEG: usize = LEG_FIELDS.len() + 2 * COMPONENTS.len() + 2;
/// Fields per row.
const WIDTH: usize = HEAD_FIELDS.len() + 3 * PER_LEG;
/// The optional last column: the trunk's heading (issue 12), written only
/// by [`CsvWriter::with_heading`] (a run whose trunk turns), so that a
/// straight climb's CSV stays as it was.
pub const HEADING_COLUMN: &str = "heading_rad";

/// The columns of `simulation.csv`, in order, with units in the names
/// (docs/plots.md): `t_s, cycle, stage, swing_leg, body_x_m, body_y_m,
/// body_z_m`, then per leg L = 1, 2, 3: `legL_phase`, angles, speeds,
/// accelerations, foot positions, slide, `legL_tauJ_{part}_Nm` for J = 1, 2
/// and every part of [`COMPONENTS`], `legL_force_x_N`, `legL_force_y_N`.
pub fn columns() -> Vec<String> {
    let mut c: Vec<String> = HEAD_FIELDS.iter().map(|s| s.to_string()).collect();
    for l in 1..=3 {
        for name in LEG_FIELDS {
            c.push(format!("leg{l}_{name}"));
        }
        for j in 1..=2 {
            for comp in COMPONENTS {
                c.push(format!("leg{l}_tau{j}_{}_Nm", comp.column));
            }
        }
        c.push(format!("leg{l}_force_x_N"));
        c.push(format!("leg{l}_force_y_N"));
    }
    c
}

/// The numbers of one leg in column order, after its phase.
fn leg_numbers(l: &LegSample) -> [Real; PER_LEG - 1] {
    let mut v = [0.0; PER_LEG - 1];
    let head = [
        l.q[0],
        l.q[1],
        l.qd[0],
        l.qd[1],
        l.qdd[0],
        l.qdd[1],
        l.foot_world.x,
        l.foot_world.y,
        l.foot_world.z,
        l.foot_body.x,
        l.foot_body.y,
        l.slide,
    ];
    v[..12].copy_from_slice(&head);
    let mut k = 12;
    for j in 0..2 {
        for c in COMPONENTS {
            v[k] = (c.of)(&l.torque)[j];
            k += 1;
        }
    }
    v[k] = l.force.x;
    v[k + 1] = l.force.y;
    v
}

/// A leg from its phase and its numbers in column order.
fn leg_from(swing: bool, v: &[Real; PER_LEG - 1]) -> LegSample {
    let mut torque = tripod_dynamics::TorqueParts::default();
    {
        let parts: [&mut [Real; 2]; 6] = [
            &mut torque.inertial,
            &mut torque.coriolis,
            &mut torque.gravity,
            &mut torque.body,
            &mut torque.foot,
            &mut torque.total,
        ];
        for (c, p) in parts.into_iter().enumerate() {
            for j in 0..2 {
                p[j] = v[12 + j * COMPONENTS.len() + c];
            }
        }
    }
    let f = 12 + 2 * COMPONENTS.len();
    LegSample {
        swing,
        q: [v[0], v[1]],
        qd: [v[2], v[3]],
        qdd: [v[4], v[5]],
        foot_world: Vec3::new(v[6], v[7], v[8]),
        foot_body: Vec2::new(v[9], v[10]),
        slide: v[11],
        torque,
        force: Vec2::new(v[f], v[f + 1]),
    }
}

/// Streams `simulation.csv`: the header on creation, then one row per
/// [`CsvWriter::write`]. Numbers are written in their shortest form that
/// reads back to the same `f64` (`ryu`), integers as digits; a negative
/// zero is written as `0` (it carries no information a reader wants, and
/// `-0.0` in a column of zeros reads as a sign that is not there); nothing
/// is allocated per row.
pub struct CsvWriter<W: Write> {
    w: csv::Writer<W>,
    heading: bool,
}

impl<W: Write> CsvWriter<W> {
    /// Starts the CSV on `w` with the header ([`columns`]).
    pub fn new(w: W) -> std::io::Result<Self> {
        let mut w = csv::Writer::from_writer(w);
        w.write_record(columns()).map_err(io)?;
        Ok(Self { w, heading: false })
    }

    /// Starts the CSV on `w` with the header ([`columns`]) and the last
    /// column [`HEADING_COLUMN`], the trunk's yaw, rad: for a run whose
    /// trunk turns (docs/plots.md "simulation.csv").
    pub fn with_heading(w: W) -> std::io::Result<Self> {
        let mut w = csv::Writer::from_writer(w);
        let mut c = columns();
        c.push(HEADING_COLUMN.to_string());
        w.write_record(c).map_err(io)?;
        Ok(Self { w, heading: true })
    }

    /// Writes one sample as one row.
    pub fn write(&mut self, s: &Sample) -> std::io::Result<()> {
        let w = &mut self.w;
        let mut buf = ryu::Buffer::new();
        w.write_field(buf.format(s.t + 0.0)).map_err(io)?;
        for k in [s.cycle + 1, s.stage + 1, s.swing_leg + 1] {
            // ryu writes integers as "3.0": write the digits into a stack buffer.
            let mut digits = [0u8; 20];
            let mut at = digits.len();
            let mut v = k;
            loop {
                at -= 1;
                digits[at] = b'0' + (v % 10) as u8;
                v /= 10;
                if v == 0 {
                    break;
                }
            }
            w.write_field(&digits[at..]).map_err(io)?;
        }
        // `v + 0.0` is `v` for every value but -0.0, which becomes +0.0.
        for v in [s.body.x, s.body.y, s.body.z] {
            w.write_field(buf.format(v + 0.0)).map_err(io)?;
        }
        for l in &s.legs {
            w.write_field(if l.swing { "swing" } else { "support" })
                .map_err(io)?;
            for v in leg_numbers(l) {
                w.write_field(buf.format(v + 0.0)).map_err(io)?;
            }
        }
        if self.heading {
            w.write_field(buf.format(s.heading + 0.0)).map_err(io)?;
        }
        w.write_record(None::<&[u8]>).map_err(io)
    }

    /// Flushes and returns the inner writer.
    pub fn finish(self) -> std::io::Result<W> {
        self.w.into_inner().map_err(|e| e.into_error())
    }
}

fn io(e: csv::Error) -> std::io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        k => std::io::Error::other(format!("{k:?}")),
    }
}

/// Reads `simulation.csv` from the file at `path`; errors name the path.
pub fn read_csv_file(path: &Path) -> Result<Vec<Sample>, Error> {
    let file = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|source| Error::Read {
        file: file.clone(),
        source,
    })?;
    read_csv(&file, std::io::BufReader::new(f))
}

/// Reads `simulation.csv` text from `reader`, checking everything it reads;
/// `source` names it in messages.
///
/// Fails with [`Error::Header`] unless the header is exactly [`columns`]
/// (same names, same order, nothing extra), [`Error::Csv`] on a row of
/// another length or text that is not UTF-8, [`Error::Value`] on a field
/// that is not a finite number (or a positive integer in `cycle`, `stage`
/// and `swing_leg`, or `swing`/`support` in a phase column), [`Error::Time`]
/// when time does not strictly increase, [`Error::TooShort`] on fewer than
/// two rows. Each names the line, the data row and the column.
pub fn read_csv<R: Read>(source: &str, reader: R) -> Result<Vec<Sample>, Error> {
    let file = source.to_string();
    let csv_err = |e: csv::Error| {
        let line = e.position().map_or(0, |p| p.line());
        let message = match e.kind() {
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => format!("the row has {len} fields but the header has {expected_len}"),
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
    let names = columns();
    let header_err = |message: String| Error::Header {
        file: file.clone(),
        message,
        expected: names.len(),
    };
    for (k, want) in names.iter().enumerate() {
        match header.get(k) {
            Some(got) if got == want => {}
            Some(got) => {
                return Err(header_err(format!(
                    "column {} is {got:?}, expected {want:?}",
                    k + 1
                )));
            }
            None => {
                return Err(header_err(format!(
                    "{} columns, the last expected is {:?}; missing from {want:?} on",
                    header.len(),
                    names[names.len() - 1]
                )));
            }
        }
    }
    let heading = header.len() == names.len() + 1 && &header[names.len()] == HEADING_COLUMN;
    if header.len() > names.len() && !heading {
        return Err(header_err(format!(
            "{} columns: {:?} after the last, {:?}, is extra",
            header.len(),
            &header[names.len()],
            names[names.len() - 1]
        )));
    }
    let mut out = Vec::new();
    let mut record = csv::StringRecord::new();
    while rdr.read_record(&mut record).map_err(csv_err)? {
        let row = out.len() + 1;
        let line = record.position().map_or(row as u64 + 1, |p| p.line());
        let bad = |k: usize, message: String| Error::Value {
            file: file.clone(),
            line,
            row,
            column: names[k].clone(),
            message,
        };
        let num = |k: usize| -> Result<Real, Error> {
            let field = &record[k];
            let x: Real = field
                .parse()
                .map_err(|_| bad(k, format!("{field:?} is not a number")))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(bad(k, format!("{field} is not a finite number")))
            }
        };
        let int = |k: usize, max: usize| -> Result<usize, Error> {
            let field = &record[k];
            match field.parse::<usize>() {
                Ok(v) if (1..=max).contains(&v) => Ok(v - 1),
                _ => Err(bad(
                    k,
                    format!("{field:?} is not a whole number from 1 to {max}"),
                )),
            }
        };
        let mut s = Sample {
            t: num(0)?,
            cycle: int(1, usize::MAX)?,
            stage: int(2, 3)?,
            swing_leg: int(3, 3)?,
            body: Vec3::new(num(4)?, num(5)?, num(6)?),
            ..Sample::default()
        };
        if heading {
            s.heading = num(WIDTH)?;
        }
        for (i, leg) in s.legs.iter_mut().enumerate() {
            let at = HEAD_FIELDS.len() + i * PER_LEG;
            let swing = match &record[at] {
                "swing" => true,
                "support" => false,
                other => {
                    return Err(bad(at, format!("{other:?} is neither swing nor support")));
                }
            };
            let mut v = [0.0; PER_LEG - 1];
            for (k, x) in v.iter_mut().enumerate() {
                *x = num(at + 1 + k)?;
            }
            *leg = leg_from(swing, &v);
        }
        if let Some(prev) = out.last().map(|p: &Sample| p.t)
            && s.t <= prev
        {
            return Err(Error::Time {
                file: file.clone(),
                line,
                row,
                message: format!("time must increase strictly: {} s after {prev} s", s.t),
            });
        }
        out.push(s);
    }
    debug_assert_eq!(WIDTH, names.len());
    check_samples(&file, &out)?;
    Ok(out)
}
