//! The model's contact meshes copied into the export folder and referenced by relative file
//! name. OpenSim 4.6 opens a `ContactMesh` `filename` relative to the folder of the model file
//! (and nowhere else; see `handsim_mesh::resolve_mesh_path`), so a mesh beside the `.osim`
//! named by its bare file name keeps the folder loadable wherever it is moved.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use handsim_osim::{ContactShape, Model};

use super::write_atomic::write_atomic;
use crate::error::{ErrorKind, TaskError};

/// Copies every `ContactMesh` file of `model` into `folder` (atomically) and rewrites its
/// `filename` to the bare name there; returns the files written. Two meshes with one file name
/// from different folders get their geometry's name as prefix.
///
/// # Errors
/// [`ErrorKind::Io`] naming the mesh (geometry and file) that cannot be read or written.
pub(crate) fn relocate_contact_meshes(
    model: &mut Model,
    folder: &Path,
) -> Result<Vec<PathBuf>, TaskError> {
    let mut taken = BTreeSet::new();
    let mut copied: Vec<(PathBuf, String)> = Vec::new();
    let mut written = Vec::new();
    for g in &mut model.contact_geometry {
        let ContactShape::Mesh { filename, resolved } = &mut g.shape else {
            continue;
        };
        let source = resolved.canonicalize().unwrap_or_else(|_| resolved.clone());
        // The same source file used by two geometries is copied once.
        if let Some((_, name)) = copied.iter().find(|(s, _)| *s == source) {
            *filename = name.clone();
            *resolved = folder.join(name.as_str());
            continue;
        }
        let base = resolved.file_name().map_or_else(
            || format!("{}.obj", g.name),
            |n| n.to_string_lossy().into_owned(),
        );
        let name = if taken.contains(&base) {
            format!("{}_{base}", g.name)
        } else {
            base
        };
        let bytes = std::fs::read(&source).map_err(|e| {
            TaskError::bare(
                ErrorKind::Io,
                format!(
                    "export: contact geometry {:?}: cannot read mesh {}: {e}",
                    g.name,
                    source.display()
                ),
            )
        })?;
        let dest = folder.join(&name);
        write_atomic(&dest, &bytes)?;
        taken.insert(name.clone());
        copied.push((source, name.clone()));
        written.push(dest.clone());
        *filename = name;
        *resolved = dest;
    }
    Ok(written)
}
