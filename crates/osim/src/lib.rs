//! Reads OpenSim `.osim` documents (3.x and 4.x) into a typed, validated model.
#![warn(missing_docs)]

pub mod upgrade;
pub mod xml;
