//! Reading a task file: TOML → [`TaskFile`] with located schema errors, then `extends` chains
//! merged into one [`Task`] whose every value remembers the file it came from.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::error::{ErrorKind, Location, TaskError};
use crate::quantity::Quantity;
use crate::schema::{
    Edit, GraspSpec, MaterialSpec, Name, ObjectiveSpec, OptimizerSpec, OutputSpec, ParametersSpec,
    SimulationSpec, TaskFile, SCHEMA,
};
use crate::source_file::SourceFile;

/// How deep `extends` chains may go (a longer chain is almost certainly a cycle).
const MAX_EXTENDS_DEPTH: usize = 8;

/// A value and the index (into [`Task::files`]) of the file it was written in.
#[derive(Clone, Debug)]
pub struct Sourced<T> {
    /// Index into [`Task::files`].
    pub file: usize,
    /// The value.
    pub value: T,
}

/// A loaded task: the merged content of a task file and the files it extends.
#[derive(Clone, Debug)]
pub struct Task {
    /// Task name (the last file's `name`, else its file stem).
    pub name: String,
    /// Description (the last one given).
    pub description: String,
    /// The files read, the extended ones first; the last is the one loaded.
    pub files: Vec<SourceFile>,
    /// The `model` key as written.
    pub model: Sourced<Spanned<String>>,
    /// The base model file it resolves to.
    pub model_path: PathBuf,
    /// Materials by name (a later file's entry replaces an earlier one).
    pub materials: BTreeMap<String, Sourced<Spanned<MaterialSpec>>>,
    /// Edits in order: the extended file's first.
    pub edits: Vec<Sourced<Spanned<Edit>>>,
    /// Initial posture, merged key by key (a later file overrides a coordinate).
    pub initial_posture: Vec<Sourced<(Name, Spanned<Quantity>)>>,
    /// `[initial_posture]`'s `grasp` (the last file that has one).
    pub grasp: Option<Sourced<Spanned<GraspSpec>>>,
    /// `[simulation]` (the last file's).
    pub simulation: Option<Sourced<SimulationSpec>>,
    /// `[[outputs]]` (the last file that has any).
    pub outputs: Vec<Sourced<Spanned<OutputSpec>>>,
    /// `[parameters]`.
    pub parameters: Option<Sourced<ParametersSpec>>,
    /// `[objective]`.
    pub objective: Option<Sourced<ObjectiveSpec>>,
    /// `[optimizer]`.
    pub optimizer: Option<Sourced<OptimizerSpec>>,
}

impl Task {
    /// The location of a spanned value written in file `file`.
    pub fn at<T>(&self, file: usize, value: &Spanned<T>) -> Location {
        self.files[file].at(value)
    }
}

/// Where relative `model` names are looked for: `$HANDSIM_SHARED_MODELS` first, then the task
/// file's folder. Absolute names are used as they are.
pub fn resolve_model_path(name: &str, task_dir: &Path) -> Result<PathBuf, Vec<PathBuf>> {
    let p = Path::new(name);
    let mut tried = Vec::new();
    if p.is_absolute() {
        tried.push(p.to_path_buf());
    } else {
        if let Some(shared) = std::env::var_os("HANDSIM_SHARED_MODELS") {
            tried.push(PathBuf::from(shared).join(p));
        }
        tried.push(task_dir.join(p));
    }
    match tried.iter().find(|c| c.is_file()) {
        Some(c) => Ok(c.clone()),
        None => Err(tried),
    }
}

/// Parses one task file's text (no `extends` processing). Schema errors are located.
pub fn parse_task_file(source: &SourceFile) -> Result<TaskFile, TaskError> {
    let root = toml::de::DeTable::parse(&source.text)
        .map_err(|e| toml_error(source, &e, ErrorKind::Syntax))?;
    let file = TaskFile::deserialize(toml::de::Deserializer::from(root))
        .map_err(|e| toml_error(source, &e, ErrorKind::Schema))?;
    if file.schema.get_ref() != SCHEMA {
        return Err(TaskError::at(
            ErrorKind::Schema,
            &source.at(&file.schema),
            format!(
                "unknown schema {:?}: this reader knows {SCHEMA:?}",
                file.schema.get_ref()
            ),
        ));
    }
    Ok(file)
}

fn toml_error(source: &SourceFile, e: &toml::de::Error, kind: ErrorKind) -> TaskError {
    let message = e.message().trim().to_string();
    match e.span() {
        Some(span) => TaskError::at(kind, &source.locate(span), message),
        None => TaskError::at(
            kind,
            &Location {
                file: source.path.clone(),
                line: 1,
                column: 1,
                key: String::new(),
            },
            message,
        ),
    }
}

/// Reads a task file and the files it `extends`, merged.
///
/// Merge rules (base first, then each extending file): `name`, `description`, `model`,
/// `[simulation]`, `[parameters]`, `[objective]`, `[optimizer]` and `[[outputs]]` are replaced
/// when the later file has them; `[materials]` and `[initial_posture]` are merged key by key
/// (its `grasp` table replaced as a whole);
/// `[[edits]]` are appended.
pub fn load_task(path: &Path) -> Result<Task, TaskError> {
    // Collect the chain: the loaded file last.
    let mut chain: Vec<(SourceFile, TaskFile)> = Vec::new();
    let mut next = path.to_path_buf();
    loop {
        let source = SourceFile::read(&next)?;
        let file = parse_task_file(&source)?;
        let extends = file.extends.clone();
        chain.push((source, file));
        let Some(ext) = extends else { break };
        let (src, _) = chain.last().expect("just pushed");
        let at = src.at(&ext);
        if chain.len() > MAX_EXTENDS_DEPTH {
            return Err(TaskError::at(
                ErrorKind::Schema,
                &at,
                format!("`extends` chain longer than {MAX_EXTENDS_DEPTH} files (a cycle?)"),
            ));
        }
        let dir = src.path.parent().unwrap_or(Path::new(".")).to_path_buf();
        next = dir.join(ext.get_ref());
        if !next.is_file() {
            return Err(TaskError::at(
                ErrorKind::Io,
                &at,
                format!("extended task file {} not found", next.display()),
            ));
        }
    }
    chain.reverse();
    merge(chain, path)
}

fn merge(chain: Vec<(SourceFile, TaskFile)>, path: &Path) -> Result<Task, TaskError> {
    let mut name = None;
    let mut description = String::new();
    let mut model: Option<Sourced<Spanned<String>>> = None;
    let mut materials = BTreeMap::new();
    let mut edits = Vec::new();
    let mut posture: Vec<Sourced<(Name, Spanned<Quantity>)>> = Vec::new();
    let mut grasp = None;
    let mut simulation = None;
    let mut outputs = Vec::new();
    let mut parameters = None;
    let mut objective = None;
    let mut optimizer = None;
    let mut files = Vec::new();
    for (i, (source, f)) in chain.into_iter().enumerate() {
        files.push(source);
        if let Some(n) = f.name {
            name = Some(n);
        }
        if let Some(d) = f.description {
            description = d;
        }
        if let Some(m) = f.model {
            model = Some(Sourced { file: i, value: m });
        }
        for (k, v) in f.materials.unwrap_or_default() {
            materials.insert(k, Sourced { file: i, value: v });
        }
        edits.extend(
            f.edits
                .unwrap_or_default()
                .into_iter()
                .map(|e| Sourced { file: i, value: e }),
        );
        let initial = f.initial_posture.unwrap_or_default();
        if let Some(g) = initial.grasp {
            grasp = Some(Sourced { file: i, value: g });
        }
        for (k, v) in initial.coordinates {
            posture.retain(|p| p.value.0.get_ref() != k.get_ref());
            posture.push(Sourced {
                file: i,
                value: (k, v),
            });
        }
        if let Some(s) = f.simulation {
            simulation = Some(Sourced { file: i, value: s });
        }
        if let Some(o) = f.outputs {
            outputs = o
                .into_iter()
                .map(|o| Sourced { file: i, value: o })
                .collect();
        }
        if let Some(p) = f.parameters {
            parameters = Some(Sourced { file: i, value: p });
        }
        if let Some(o) = f.objective {
            objective = Some(Sourced { file: i, value: o });
        }
        if let Some(o) = f.optimizer {
            optimizer = Some(Sourced { file: i, value: o });
        }
    }
    let last = files.last().expect("at least one file");
    let model = model.ok_or_else(|| {
        TaskError::at(
            ErrorKind::Schema,
            &Location {
                file: last.path.clone(),
                line: 1,
                column: 1,
                key: String::new(),
            },
            "missing key `model` (the base .osim model) in this file and the files it extends",
        )
    })?;
    let model_file = &files[model.file];
    let dir = model_file.path.parent().unwrap_or(Path::new("."));
    let model_path = resolve_model_path(model.value.get_ref(), dir).map_err(|tried| {
        let list: Vec<String> = tried.iter().map(|p| p.display().to_string()).collect();
        TaskError::at(
            ErrorKind::Model,
            &model_file.at(&model.value),
            format!(
                "base model {:?} not found (tried {}; relative names are looked up in $HANDSIM_SHARED_MODELS, then next to the task file)",
                model.value.get_ref(),
                list.join(", ")
            ),
        )
    })?;
    Ok(Task {
        name: name.unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        }),
        description,
        files,
        model,
        model_path,
        materials,
        edits,
        initial_posture: posture,
        grasp,
        simulation,
        outputs,
        parameters,
        objective,
        optimizer,
    })
}
