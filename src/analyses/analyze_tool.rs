//! The AnalyzeTool loop with a coordinates file: for every frame, pose the model, assemble it
//! as OpenSim does, and record MuscleAnalysis (lengths, moment arms) and BodyKinematics
//! (mass-centre positions and orientations) rows.
//!
//! Per frame k (OpenSim `SimbodyEngine::formCompleteStorages` then `AnalyzeTool::run`):
//! 1. q ← the motion's q(t_k), u ← the spline speeds u(t_k) (every coordinate, dependent ones
//!    at 0 when the file has no column for them; a locked coordinate stays at its lock value
//!    whatever its column says, behaviour 62), time ← t_k;
//! 2. `Model::assemble` (couplers, locks, loops; independent coordinates tracked at their
//!    values). OpenSim runs over the motion twice (once while forming the states, once in the
//!    analysis loop, the second pass targeting the first pass's q), and each assembly starts
//!    from the previous frame's solution ([`AssemblyMode::OpenSimTracking`], see
//!    [`super::opensim_tracking`]); [`AssemblyMode::PerFrame`] assembles each frame afresh
//!    from its own q instead (frames independent, parallel);
//! 3. realize; record: Length = path length of each selected muscle; MomentArm_c = moment arm
//!    of each selected muscle about coordinate c; Positions = body mass centres and
//!    body-fixed XYZ angles (see [`super::body_kinematics`]); optionally the path lengthening
//!    speeds (a handsim extra, see [`AnalyzeOptions::lengthening_speeds`]).
//!
//! In [`AssemblyMode::PerFrame`] frames are independent, so they are split over
//! [`AnalyzeOptions::threads`] threads, one [`State`] each; the results do not depend on the
//! thread count. OpenSim's tracking is sequential and uses one thread.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use handsim_storage::{NumberFormat, Table};

use crate::model::{Model, State};

use super::body_kinematics;
use super::coordinate_motion::CoordinateMotion;
use super::error::{AnalysisError, Result};
use super::muscle_analysis::{self, Selection};
use super::opensim_tracking::{with_lock_values, Tracker};

/// How each frame's configuration is assembled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AssemblyMode {
    /// As OpenSim's AnalyzeTool: `assembly_passes` sweeps over the motion, each assembly
    /// starting from the previous solution (sequential).
    #[default]
    OpenSimTracking,
    /// Each frame assembled `assembly_passes` times from its own q (frames in parallel).
    PerFrame,
}

/// What to compute and how to name it.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct AnalyzeOptions {
    /// Prefix of the output file names (OpenSim: the AnalyzeTool's name, which the GUI sets to
    /// the model's name); `None` = the model's name.
    pub name: Option<String>,
    /// Muscles to report (OpenSim `muscle_list`, default `all`).
    pub muscles: Selection,
    /// Coordinates to write moment-arm files for (`moment_arm_coordinate_list`, default `all`).
    pub moment_arm_coordinates: Selection,
    /// Write the `MomentArm_*` files (OpenSim `compute_moments`, default true).
    pub moment_arms: bool,
    /// Write `<name>_BodyKinematics_pos_global.sto` (default true).
    pub body_kinematics: bool,
    /// BodyKinematics angles in degrees (OpenSim's default `in_degrees = true`).
    pub body_kinematics_in_degrees: bool,
    /// Also write `<name>_MuscleAnalysis_LengtheningSpeed.sto` (handsim extra; not an OpenSim
    /// file): dL/dt (m/s) of each selected muscle's path with the spline speeds of the
    /// independent coordinates and the dependent speeds that follow from them
    /// (u = Σᵢ uᵢ·cᵢ over the coupling vectors). OpenSim's AnalyzeTool leaves the dependent
    /// speeds at 0 (Model::assemble does not project u), so its velocities across coupled
    /// joints are not consistent with its lengths; handsim's are.
    pub lengthening_speeds: bool,
    /// How frames are assembled (default: as OpenSim).
    pub assembly: AssemblyMode,
    /// Sweeps over the motion ([`AssemblyMode::OpenSimTracking`]) or assemblies per frame
    /// ([`AssemblyMode::PerFrame`]); OpenSim: 2.
    pub assembly_passes: usize,
    /// Worker threads (0 or 1 = this thread only).
    pub threads: usize,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        AnalyzeOptions {
            name: None,
            muscles: Selection::All,
            moment_arm_coordinates: Selection::All,
            moment_arms: true,
            body_kinematics: true,
            body_kinematics_in_degrees: true,
            lengthening_speeds: false,
            assembly: AssemblyMode::OpenSimTracking,
            assembly_passes: 2,
            threads: 1,
        }
    }
}

/// The result tables, ready to be written. Each table is one OpenSim `Storage`: its name is
/// the storage name (`Length`, `MomentArm_<coordinate>`, `Positions`, `LengtheningSpeed`), its
/// description the analysis's header text.
#[derive(Clone, Debug)]
pub struct AnalyzeResults {
    /// The output-name prefix.
    pub name: String,
    /// `Length`.
    pub length: Table,
    /// `MomentArm_<coordinate>`, in the selection's order.
    pub moment_arms: Vec<Table>,
    /// `Positions` (BodyKinematics), if requested.
    pub body_positions: Option<Table>,
    /// `LengtheningSpeed`, if requested.
    pub lengthening_speed: Option<Table>,
    /// Frames whose assembly failed. OpenSim then retries with the constraints relaxed to
    /// weighted goals and goes on; handsim cannot relax them yet and goes on with the frame's
    /// targets (dependent coordinates from the previous solution), so results at those frames
    /// differ from OpenSim's. Each entry names the frame, its time and Simbody's message.
    pub warnings: Vec<String>,
}

impl AnalyzeResults {
    /// `(file name, table)` of every output, in OpenSim's naming:
    /// `<name>_MuscleAnalysis_<storage>.sto`, `<name>_BodyKinematics_pos_global.sto`.
    pub fn files(&self) -> Vec<(String, &Table)> {
        let ma = |s: &Table| format!("{}_MuscleAnalysis_{}.sto", self.name, s.name());
        let mut v = vec![(ma(&self.length), &self.length)];
        for s in &self.moment_arms {
            v.push((ma(s), s));
        }
        if let Some(s) = &self.lengthening_speed {
            v.push((ma(s), s));
        }
        if let Some(s) = &self.body_positions {
            v.push((format!("{}_BodyKinematics_pos_global.sto", self.name), s));
        }
        v
    }

    /// Writes every file into `dir` (created if missing) in the layout of OpenSim's legacy
    /// `Storage::print` with `precision` decimals (OpenSim's `output_precision`: every number
    /// `printf("%<8+p>.<p>f")`, see [`NumberFormat::Fixed`]), each atomically; returns the
    /// paths written. OpenSim's AnalyzeTool default is 8; the reference outputs in
    /// `tests/reference/analyze` use 17.
    pub fn write(&self, dir: &Path, precision: usize) -> Result<Vec<PathBuf>> {
        if !(1..=20).contains(&precision) {
            return Err(AnalysisError::Options(format!(
                "output precision must be 1..=20 decimals, got {precision}"
            )));
        }
        std::fs::create_dir_all(dir).map_err(|e| AnalysisError::Write {
            path: dir.to_path_buf(),
            message: format!("cannot create the output folder: {e}"),
        })?;
        let mut written = Vec::new();
        for (file, table) in self.files() {
            let p = dir.join(file);
            handsim_storage::write_legacy(table, &p, NumberFormat::Fixed(precision)).map_err(
                |e| AnalysisError::Write {
                    path: p.clone(),
                    message: e.to_string(),
                },
            )?;
            written.push(p);
        }
        Ok(written)
    }
}

/// Runs the analyses over every frame of `motion` (see the module documentation).
/// `osim` must be the typed model `model` was built from.
pub fn analyze(
    osim: &handsim_osim::Model,
    model: &Arc<Model>,
    motion: &CoordinateMotion,
    options: &AnalyzeOptions,
) -> Result<AnalyzeResults> {
    let muscles = muscle_analysis::select_muscles(osim, &options.muscles)?;
    let coords = if options.moment_arms {
        muscle_analysis::select_coordinates(osim, &options.moment_arm_coordinates)?
    } else {
        Vec::new()
    };
    if motion.coordinates.len() != model.coordinates().len()
        || motion
            .coordinates
            .iter()
            .zip(model.coordinates())
            .any(|(a, b)| *a != b.name)
    {
        return Err(AnalysisError::Options(format!(
            "the motion {} was mapped onto a different model than {:?}",
            motion.source_name,
            model.name()
        )));
    }
    let plan = Plan::new(osim, model, &muscles, &coords, options)?;

    // evaluate frames, in contiguous chunks per thread
    let n = motion.num_frames();
    let threads = match options.assembly {
        AssemblyMode::OpenSimTracking => 1,
        AssemblyMode::PerFrame => options.threads.clamp(1, n.max(1)),
    };
    let chunk = n.div_ceil(threads);
    let rows: Vec<Result<(Vec<FrameRow>, Vec<String>)>> = if threads == 1 {
        vec![plan.frames(model, motion, 0..n)]
    } else {
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads)
                .map(|k| {
                    let range = (k * chunk).min(n)..((k + 1) * chunk).min(n);
                    let plan = &plan;
                    s.spawn(move || plan.frames(model, motion, range))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        Err(AnalysisError::Options("an analysis thread panicked".into()))
                    })
                })
                .collect()
        })
    };

    // collect into the storages
    let name = options.name.clone().unwrap_or_else(|| osim.name.clone());
    let mut length = muscle_analysis::length_storage(osim, &muscles);
    let mut moment_arms: Vec<Table> = coords
        .iter()
        .map(|&c| muscle_analysis::moment_arm_storage(osim, &muscles, &osim.coordinates[c].name))
        .collect();
    let mut body_positions = options
        .body_kinematics
        .then(|| body_kinematics::positions_storage(osim, options.body_kinematics_in_degrees));
    let mut lengthening_speed = options.lengthening_speeds.then(|| {
        let mut s = muscle_analysis::length_storage(osim, &muscles);
        s.set_name("LengtheningSpeed");
        s
    });
    let mut warnings = Vec::new();
    let mut frame = 0;
    for chunk in rows {
        let (chunk_rows, chunk_warnings) = chunk?;
        warnings.extend(chunk_warnings);
        for row in chunk_rows {
            // Row lengths match the labels by construction; a mismatch is a located error.
            let push = |s: &mut Table, values: &[f64]| {
                s.push_row(row.time, values)
                    .map_err(|e| AnalysisError::Frame {
                        frame,
                        time: row.time,
                        message: e.to_string(),
                    })
            };
            push(&mut length, &row.lengths)?;
            for (j, s) in moment_arms.iter_mut().enumerate() {
                push(s, &row.moment_arms[j])?;
            }
            if let Some(s) = body_positions.as_mut() {
                push(s, &row.body_positions)?;
            }
            if let Some(s) = lengthening_speed.as_mut() {
                push(s, &row.speeds)?;
            }
            frame += 1;
        }
    }
    Ok(AnalyzeResults {
        name,
        length,
        moment_arms,
        body_positions,
        lengthening_speed,
        warnings,
    })
}

fn relaxed_warning(frame: usize, time: f64, accuracy: f64) -> String {
    format!(
        "frame {frame} (t = {time} s): assembled only at the relaxed accuracy {accuracy:e} \
         (OpenSim relaxes the constraints there instead; results at this frame may differ)"
    )
}

/// One frame's recorded values.
struct FrameRow {
    time: f64,
    lengths: Vec<f64>,
    /// `[selected coordinate][selected muscle]`.
    moment_arms: Vec<Vec<f64>>,
    body_positions: Vec<f64>,
    speeds: Vec<f64>,
}

/// Index maps from the user's selection to the simulator model.
struct Plan<'a> {
    osim: &'a handsim_osim::Model,
    /// Path index of each selected muscle.
    paths: Vec<usize>,
    /// Coordinate index (simulator model) of each selected coordinate.
    coords: Vec<usize>,
    /// Simulator body index of each osim body.
    bodies: Vec<usize>,
    options: &'a AnalyzeOptions,
}

impl<'a> Plan<'a> {
    fn new(
        osim: &'a handsim_osim::Model,
        model: &Model,
        muscles: &[usize],
        coords: &[usize],
        options: &'a AnalyzeOptions,
    ) -> Result<Plan<'a>> {
        let missing = |what: &str, name: &str| {
            AnalysisError::Options(format!(
                "{what} {name:?} of the typed model is missing from the simulator model"
            ))
        };
        let paths = muscles
            .iter()
            .map(|&f| {
                let n = osim.forces[f].name();
                model.path_index(n).ok_or_else(|| missing("muscle path", n))
            })
            .collect::<Result<Vec<_>>>()?;
        let coords = coords
            .iter()
            .map(|&c| {
                let n = &osim.coordinates[c].name;
                model
                    .coordinate_index(n)
                    .ok_or_else(|| missing("coordinate", n))
            })
            .collect::<Result<Vec<_>>>()?;
        let bodies = (0..osim.bodies.len())
            .map(|b| {
                model
                    .body_of_osim(b)
                    .ok_or_else(|| missing("body", &osim.bodies[b].name))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Plan {
            osim,
            paths,
            coords,
            bodies,
            options,
        })
    }

    fn frames(
        &self,
        model: &Arc<Model>,
        motion: &CoordinateMotion,
        range: std::ops::Range<usize>,
    ) -> Result<(Vec<FrameRow>, Vec<String>)> {
        let mut st = State::new(Arc::clone(model)).map_err(|e| AnalysisError::Frame {
            frame: range.start,
            time: motion.times.get(range.start).copied().unwrap_or(f64::NAN),
            message: format!("cannot create a state: {e}"),
        })?;
        let (np, nc) = (model.paths().len(), model.coordinates().len());
        let mut all_ma = vec![0.0; if self.coords.is_empty() { 0 } else { np * nc }];
        let mut rotations = vec![[[0.0; 3]; 3]; self.bodies.len()];
        let mut origins = vec![[0.0; 3]; self.bodies.len()];
        let mut rows = Vec::with_capacity(range.len());
        let mut warnings = Vec::new();
        // a failed assembly: warn and go on from the frame's targets (see AnalyzeResults)
        let give_up = |st: &mut State,
                       frame: usize,
                       time: f64,
                       targets: &[f64],
                       previous: &[f64],
                       e: &dyn std::fmt::Display|
         -> Result<(Vec<f64>, String)> {
            let warning = format!(
                "frame {frame} (t = {time} s): assembly failed, constraints not satisfied there \
                 (OpenSim would relax them): {}",
                e.to_string().lines().last().unwrap_or_default()
            );
            let q: Vec<f64> = model
                .coordinates()
                .iter()
                .enumerate()
                .map(|(i, c)| if c.dependent { previous[i] } else { targets[i] })
                .collect();
            st.set_all_q(&q).map_err(|e| AnalysisError::Frame {
                frame,
                time,
                message: e.to_string(),
            })?;
            Ok((q, warning))
        };
        let fail_at = |k: usize, message: String| AnalysisError::Frame {
            frame: k,
            time: motion.times[k],
            message,
        };
        // OpenSim's tracking: the first passes only produce targets for the last one
        let tracking = self.options.assembly == AssemblyMode::OpenSimTracking;
        let mut tracker = None;
        let mut targets: Vec<Vec<f64>> = Vec::new();
        if tracking {
            let mut t = Tracker::init(&mut st)
                .map_err(|e| fail_at(range.start, format!("initial assembly failed: {e}")))?;
            // first sweeps: every frame of the file (padding included), as formCompleteStorages
            let ns = motion.num_sweep_frames();
            let mut sweep: Vec<Vec<f64>> = (0..ns)
                .map(|k| with_lock_values(model, motion.sweep_q_frame(k).to_vec()))
                .collect();
            for _ in 1..self.options.assembly_passes.max(1) {
                for (k, target) in sweep.iter_mut().enumerate() {
                    st.set_time(motion.sweep_times[k]);
                    st.set_all_u(motion.sweep_u_frame(k))
                        .map_err(|e| fail_at(range.start, e.to_string()))?;
                    let analysed = (motion.sweep_offset..motion.sweep_offset + motion.num_frames())
                        .contains(&k);
                    let previous = st.q().to_vec();
                    match t.track(&mut st, target) {
                        Ok(relaxed) => {
                            if let (Some(a), true) = (relaxed, analysed) {
                                warnings.push(relaxed_warning(
                                    k - motion.sweep_offset,
                                    motion.sweep_times[k],
                                    a,
                                ));
                            }
                            *target = st.q().to_vec();
                        }
                        // outside the analysed range (e.g. low-pass padding beyond a coupler's
                        // range) quietly, inside with a warning
                        Err(e) => {
                            let frame = k as isize - motion.sweep_offset as isize;
                            let q = if analysed {
                                let (q, w) = give_up(
                                    &mut st,
                                    frame as usize,
                                    motion.sweep_times[k],
                                    target,
                                    &previous,
                                    &e,
                                )?;
                                warnings.push(w);
                                q
                            } else {
                                target.clone()
                            };
                            t.reset(&q);
                            *target = q;
                        }
                    }
                }
            }
            targets = range
                .clone()
                .map(|k| sweep[motion.sweep_offset + k].clone())
                .collect();
            tracker = Some(t);
        }
        for (j, k) in range.clone().enumerate() {
            let time = motion.times[k];
            let fail = |message: String| fail_at(k, message);
            st.set_time(time);
            st.set_all_u(motion.u_frame(k))
                .map_err(|e| fail(e.to_string()))?;
            let previous = st.q().to_vec();
            if let Some(t) = tracker.as_mut() {
                match t.track(&mut st, &targets[j]) {
                    Ok(Some(a)) => warnings.push(relaxed_warning(k, time, a)),
                    Ok(None) => {}
                    Err(e) => {
                        let (q, w) = give_up(&mut st, k, time, &targets[j], &previous, &e)?;
                        warnings.push(w);
                        t.reset(&q);
                    }
                }
            } else {
                st.set_all_q(&with_lock_values(model, motion.q_frame(k).to_vec()))
                    .map_err(|e| fail(e.to_string()))?;
                for _ in 0..self.options.assembly_passes {
                    if let Err(e) = st.assemble() {
                        let targets = with_lock_values(model, motion.q_frame(k).to_vec());
                        let (_, w) = give_up(&mut st, k, time, &targets, &previous, &e)?;
                        warnings.push(w);
                        break;
                    }
                }
            }
            st.realize().map_err(|e| fail(e.to_string()))?;
            let lengths = self.paths.iter().map(|&p| st.path_length(p)).collect();
            let mut moment_arms = Vec::with_capacity(self.coords.len());
            if !self.coords.is_empty() {
                st.moment_arms(&mut all_ma)
                    .map_err(|e| fail(format!("moment arms: {e}")))?;
                for &c in &self.coords {
                    moment_arms.push(self.paths.iter().map(|&p| all_ma[p * nc + c]).collect());
                }
            }
            let mut body_positions = Vec::new();
            if self.options.body_kinematics {
                let t = st.body_transforms();
                for (b, &sb) in self.bodies.iter().enumerate() {
                    let x = &t[12 * sb..12 * sb + 12];
                    rotations[b] = [[x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]];
                    origins[b] = [x[9], x[10], x[11]];
                }
                body_kinematics::positions_row(
                    self.osim,
                    &rotations,
                    &origins,
                    self.options.body_kinematics_in_degrees,
                    &mut body_positions,
                );
            }
            let mut speeds = Vec::new();
            if self.options.lengthening_speeds {
                // u on the constraint manifold from the spline speeds of the independent
                // coordinates: u = Σᵢ uᵢ·cᵢ (cᵢ = coupling vector of coordinate i, exact for
                // constraints linear in u). A least-squares projection of the raw u (dependent
                // speeds 0) would also shrink the independent speeds.
                let coords = model.coordinates();
                let mut u = vec![0.0; coords.len()];
                for (i, ci) in coords.iter().enumerate() {
                    let ui = motion.u_frame(k)[i];
                    if ci.dependent || ci.locked || ui == 0.0 {
                        continue;
                    }
                    let c = st
                        .coupling_vector(i)
                        .map_err(|e| fail(format!("coupling vector: {e}")))?;
                    for (j, cj) in coords.iter().enumerate() {
                        u[j] += ui * c[cj.u_index];
                    }
                }
                st.set_all_u(&u).map_err(|e| fail(e.to_string()))?;
                for &p in &self.paths {
                    speeds.push(
                        st.lengthening_speed(p)
                            .map_err(|e| fail(format!("lengthening speed: {e}")))?,
                    );
                }
            }
            rows.push(FrameRow {
                time,
                lengths,
                moment_arms,
                body_positions,
                speeds,
            });
        }
        Ok((rows, warnings))
    }
}
