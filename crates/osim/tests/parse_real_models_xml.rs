//! The XML layer parses every shared model (this guards the `::` tag trap and position tracking).

use std::path::PathBuf;

fn shared_models() -> Option<PathBuf> {
    let dir = std::env::var_os("HANDSIM_SHARED_MODELS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/models")
        });
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "SKIPPED: shared models not found at {} (set HANDSIM_SHARED_MODELS)",
            dir.display()
        );
        None
    }
}

#[test]
fn every_shared_model_parses_as_xml() {
    let Some(dir) = shared_models() else { return };
    for f in [
        "arms/Hand_Wrist_Model_for_development.osim",
        "mobl/MOBL_ARMS_41.osim",
        "opensim-models/arm26.osim",
        "opensim-models/Tug_of_War_Millard.osim",
    ] {
        let path = dir.join(f);
        let bytes = std::fs::read(&path).unwrap();
        let doc = handsim_osim::xml::parse(&bytes, &path).unwrap();
        assert_eq!(doc.root.name, "OpenSimDocument");
        assert_eq!(doc.root.children[0].name, "Model");
    }
}
