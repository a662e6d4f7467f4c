//! Upgrades older OpenSim document layouts (3.x, pre-40000) to the 4.0 layout, on the XML tree,
//! so that the typed reader only ever sees one layout.
//!
//! SKELETON: being written; the signature is the contract the reader calls.

use crate::xml::Element;

/// A note about something the upgrade changed or could not carry over.
#[derive(Clone, Debug, PartialEq)]
pub struct UpgradeNote {
    /// Where in the source the note applies.
    pub pos: crate::xml::Pos,
    /// What happened.
    pub message: String,
}

/// Rewrites `model` (the `<Model>` element of a document whose `OpenSimDocument Version` is
/// `version`; 10500 when there is no `OpenSimDocument` root) in place into the layout of a
/// Version 40000 document. Does nothing for `version >= 40000`.
///
/// Errors are messages located by the element they concern.
pub fn upgrade_model(model: &mut Element, version: u32) -> Result<Vec<UpgradeNote>, UpgradeNote> {
    let _ = model;
    if version >= 40000 {
        return Ok(Vec::new());
    }
    Ok(Vec::new())
}
