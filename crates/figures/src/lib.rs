//! SVG figures of handsim's studies and simulations, in the style of McFarland et al. 2023.
//!
//! Each figure is a function taking a plain data struct and an output path (and a `*_svg`
//! twin returning the text); loaders build the structs from the files the study engine and the
//! simulator write. Drawing uses plotters' SVG backend only: text is written as `<text>`
//! elements with a generic `sans-serif` family, so no font library is needed and the same
//! data give the same bytes. Files are written atomically (temporary file + rename).
//!
//! | figure | data | function | loader |
//! | --- | --- | --- | --- |
//! | 1 grip force by wrist posture, normative band | [`GripByPosture`] | [`grip_by_posture`] | [`render_grip_postures`] |
//! | 2 digit shares of grip force | [`DigitShares`] | [`digit_shares`] | [`StudyFolder::top5`] |
//! | 3 activations of the top 5 runs | [`Activations`] | [`activations`] | [`StudyFolder::top5_activations`] |
//! | 4 pinch force components, 17 % limit | [`PinchComponents`] | [`pinch_components`] | [`StudyFolder::top5`] |
//! | 5 convergence (best so far) | [`Convergence`] | [`convergence`] | [`StudyFolder::convergence`] |
//! | 6 tenodesis MCP/PIP/DIP vs wrist | [`Tenodesis`] | [`tenodesis`] | [`load_tenodesis`] |
//! | 7 hand opening activations, reserves | [`HandOpening`] | [`hand_opening`] | [`load_hand_opening`] |
//!
//! # The command
//!
//! `handsim plot STUDY_DIR... --out DIR` (in `handsim-cli`) calls [`render_study`] for each
//! study folder, and for several folders also [`render_grip_postures`] (folder names as posture
//! keys) and [`render_convergence`]. [`render_tenodesis`] and [`render_hand_opening`] have no
//! command yet.
//!
//! Posture keys with published values ([`reference::published_grip`]): `self_selected`,
//! `extension_shift`, `flexion_shift`, `neutral`, `flexed`.
#![warn(missing_docs)]

mod activations;
mod category_chart;
mod convergence;
mod digit_shares;
mod error;
mod grip_posture;
mod hand_opening;
mod pinch_components;
pub mod reference;
mod render;
mod sto_loaders;
mod study_folder;
mod style;
mod svg_file;
mod tenodesis;

pub use activations::{activations, activations_svg, Activations, ACTIVATIONS_TITLE};
pub use convergence::{
    convergence, convergence_svg, Convergence, ConvergenceRun, CONVERGENCE_TITLE,
};
pub use digit_shares::{digit_shares, digit_shares_svg, DigitShares, DIGIT_TITLE};
pub use error::{FigureError, Result};
pub use grip_posture::{
    grip_by_posture, grip_by_posture_svg, GripByPosture, PostureGrip, GRIP_TITLE,
};
pub use hand_opening::{
    hand_opening, hand_opening_svg, HandOpening, MuscleGroup, Series, HAND_OPENING_TITLE,
};
pub use handsim_study::statistics::MeanSd;
pub use pinch_components::{pinch_components, pinch_components_svg, PinchComponents, PINCH_TITLE};
pub use render::{
    render_convergence, render_grip_postures, render_hand_opening, render_study, render_tenodesis,
    MetricNames, CONVERGENCE_RUNS,
};
pub use sto_loaders::{load_hand_opening, load_tenodesis};
pub use study_folder::{load_history, StudyFolder};
pub use svg_file::write_svg;
pub use tenodesis::{tenodesis, tenodesis_svg, FingerAngles, Tenodesis, TENODESIS_TITLE};
