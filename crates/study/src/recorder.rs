//! The recorder: a run's samples as `simulation.csv` (the format
//! `tripod-record` writes and reads), its stability outputs as JSON Lines
//! (`stability.jsonl`), and the samples kept in memory for the pictures; an
//! observer of the run loop, writing into the caller's writers.

use crate::{Error, Frame, Observer};
use std::io::Write;
use std::path::PathBuf;
use tripod_geometry::{LEGS, Real};
use tripod_record::{CsvWriter, Sample};

/// The run folder's per-sample stability file (a config with contacts).
pub const STABILITY_JSONL: &str = "stability.jsonl";

/// One sample's stability outputs as one JSON object (a line of
/// [`STABILITY_JSONL`]): the keys are the CSV's stability columns (a leg's
/// without its `legL_` prefix, under `legs`), `null` where the CSV has an
/// empty field; `legs` is `null` at a falling sample.
fn stability_line(
    t: Real,
    stage: usize,
    support: [bool; LEGS],
    st: &tripod_record::StabilitySample,
) -> serde_json::Value {
    let legs = st.legs.map(|legs| {
        serde_json::Value::Array(
            legs.iter()
                .enumerate()
                .map(|(i, l)| {
                    let f = &l.foot;
                    serde_json::json!({
                        "leg": i + 1,
                        "support": support[i],
                        "normal_N": f.normal,
                        "tangential_N": f.tangential,
                        "tilt_Nm": f.tilt,
                        "twist_Nm": f.twist,
                        "holding_N": f.required_holding,
                        "slip_margin_N": f.slip_margin,
                        "tilt_margin_Nm": f.tilt_margin,
                        "hip_axial_N": l.bearing[0].axial,
                        "hip_bending_Nm": l.bearing[0].bending,
                        "knee_axial_N": l.bearing[1].axial,
                        "knee_bending_Nm": l.bearing[1].bending,
                    })
                })
                .collect(),
        )
    });
    serde_json::json!({
        "t_s": t,
        "stage": stage,
        "falls": st.falls,
        "safety_factor": st.safety_factor,
        "line_moment_Nm": st.line_moment,
        "legs": legs,
    })
}

/// A writer and the path its errors name.
pub struct Sink<'w> {
    /// Where the bytes go.
    pub writer: &'w mut dyn Write,
    /// The file as the user should see it named.
    pub path: PathBuf,
}

/// The recorder of one run.
pub struct Recorder<'w> {
    csv: Option<(CsvWriter<&'w mut dyn Write>, PathBuf)>,
    jsonl: Option<Sink<'w>>,
    keep: Option<Vec<Sample>>,
    keep_limit: usize,
}

impl<'w> Recorder<'w> {
    /// A recorder writing the CSV (with the heading group for a turning
    /// trunk, the stability group for a config with contacts) to `csv`,
    /// the stability outputs to `jsonl`, and keeping up to `keep` samples
    /// in memory (`0`: none).
    ///
    /// # Errors
    /// The CSV's header could not be written.
    pub fn new(
        csv: Option<Sink<'w>>,
        jsonl: Option<Sink<'w>>,
        heading: bool,
        stability: bool,
        keep: usize,
    ) -> Result<Self, Error> {
        let csv = match csv {
            // A trunk that turns adds the heading column, a config with
            // contacts the stability group; a straight climb without
            // contacts keeps its CSV as it was (docs/plots.md "simulation.csv").
            Some(Sink { writer, path }) => {
                let w = if heading || stability {
                    CsvWriter::with_groups(writer, heading, stability)
                } else {
                    CsvWriter::new(writer)
                };
                Some((
                    w.map_err(|cause| Error::Output {
                        path: path.clone(),
                        cause,
                    })?,
                    path,
                ))
            }
            None => None,
        };
        Ok(Self {
            csv,
            jsonl,
            keep: (keep > 0).then(|| Vec::with_capacity(keep)),
            keep_limit: keep,
        })
    }

    /// Flushes the CSV; returns the samples kept.
    ///
    /// # Errors
    /// The CSV could not be flushed.
    pub fn finish(self) -> Result<Option<Vec<Sample>>, Error> {
        if let Some((w, path)) = self.csv {
            w.finish().map_err(|cause| Error::Output { path, cause })?;
        }
        if let Some(j) = self.jsonl {
            j.writer.flush().map_err(|cause| Error::Output {
                path: j.path,
                cause,
            })?;
        }
        Ok(self.keep)
    }
}

impl Observer for Recorder<'_> {
    fn observe(&mut self, f: &Frame<'_>) -> Result<(), Error> {
        let stability = f.on_wall.map(|w| *w.outputs);
        if let (Some(j), Some(st)) = (self.jsonl.as_mut(), &stability) {
            let line = stability_line(f.time, f.stage, f.support(), st);
            writeln!(j.writer, "{line}").map_err(|cause| Error::Output {
                path: j.path.clone(),
                cause,
            })?;
        }
        if self.csv.is_some()
            || self
                .keep
                .as_ref()
                .is_some_and(|k| k.len() < self.keep_limit)
        {
            let mut sample = Sample::from_tick(f.tick, f.slides);
            sample.stability = stability;
            if let Some((w, path)) = self.csv.as_mut() {
                w.write(&sample).map_err(|cause| Error::Output {
                    path: path.clone(),
                    cause,
                })?;
            }
            if let Some(k) = self.keep.as_mut().filter(|k| k.len() < self.keep_limit) {
                k.push(sample);
            }
        }
        Ok(())
    }
}
