//! The read pipeline: bytes → XML tree → (3.x upgrade) → typed, resolved [`Model`].
//!
//! Typing runs in two passes over the `<Model>` element:
//! 1. **frames**: ground, bodies (with their wrap objects) and every `PhysicalOffsetFrame`
//!    wherever it lives, registered under its absolute component path; offset-frame parents are
//!    resolved once all frames are known;
//! 2. **everything else** in dependency order: joints and coordinates, contact geometry,
//!    constraints, forces, markers, controllers. References resolve through the component
//!    registry (socket paths, absolute or relative to the socket's owner) or by name
//!    (coordinates, wrap objects, bodies, contact geometry, actuators).

mod components;
mod forces;
mod frames;
pub(crate) mod function;
mod joints;
mod prescan;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{ErrorKind, OsimError};
use crate::model::*;
use crate::node::{Node, Res};
use crate::xml::{Element, Pos};

/// Options for [`read`] and [`read_str`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReadOptions {
    /// Load models that contain component types the reader does not support, skipping them and
    /// listing them in [`ReadReport::unsupported`]. Default false: any unsupported component is
    /// an error that lists all of them.
    pub allow_unsupported: bool,
    /// Check that files the model refers to exist (contact meshes: error; display meshes:
    /// warning). Default true.
    pub check_files: bool,
    /// Folder against which relative files resolve; default: the model file's folder (for
    /// [`read_str`], the folder part of the label, if any).
    pub folder: Option<PathBuf>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            allow_unsupported: false,
            check_files: true,
            folder: None,
        }
    }
}

/// A component the reader does not support, where it was found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unsupported {
    /// The element tag (OpenSim type name), e.g. `WrapCylinderObst`.
    pub type_name: String,
    /// Its `name` attribute (may be empty).
    pub name: String,
    /// Its element path.
    pub element: String,
    /// Where it starts.
    pub pos: Pos,
    /// What was expected there.
    pub expected: String,
}

/// Something worth knowing that did not stop the read (missing display mesh, upgrade notes...).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Warning {
    /// Where, if known.
    pub pos: Option<Pos>,
    /// Element path (may be empty).
    pub element: String,
    /// What happened.
    pub message: String,
}

/// The result of a successful read.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReadReport {
    /// The typed model.
    pub model: Model,
    /// Components skipped because their type is not supported (only non-empty with
    /// [`ReadOptions::allow_unsupported`]).
    pub unsupported: Vec<Unsupported>,
    /// Warnings.
    pub warnings: Vec<Warning>,
}

/// Reads the `.osim` file at `path`.
///
/// # Errors
/// Any [`OsimError`]: unreadable file, malformed XML, bad values, dangling references,
/// unsupported components (unless allowed), ...
pub fn read(path: impl AsRef<Path>, options: &ReadOptions) -> Result<ReadReport, OsimError> {
    let path = path.as_ref();
    let label = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| {
        OsimError::new(
            ErrorKind::Io,
            label.clone(),
            None,
            "",
            format!("cannot read the file: {e}"),
        )
    })?;
    let mut opts = options.clone();
    if opts.folder.is_none() {
        opts.folder = Some(
            path.parent()
                .map(Path::to_path_buf)
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or_else(|| PathBuf::from(".")),
        );
    }
    read_bytes(&bytes, path, &opts)
}

/// Reads a model from text. `label` names the source in messages; if it looks like a path, its
/// folder is used for relative files unless [`ReadOptions::folder`] is set.
///
/// # Errors
/// As [`read`].
pub fn read_str(text: &str, label: &str, options: &ReadOptions) -> Result<ReadReport, OsimError> {
    let path = Path::new(label);
    let mut opts = options.clone();
    if opts.folder.is_none() {
        opts.folder = path
            .parent()
            .map(Path::to_path_buf)
            .filter(|p| !p.as_os_str().is_empty());
    }
    read_bytes(text.as_bytes(), path, &opts)
}

fn read_bytes(bytes: &[u8], path: &Path, opts: &ReadOptions) -> Result<ReadReport, OsimError> {
    let label = path.display().to_string();
    let doc = crate::xml::parse(bytes, path)?;
    let (mut model_el, version) = model_element(doc.root, &label)?;
    let mut warnings = Vec::new();
    expand_includes(&mut model_el, opts, &label, "Model", 0, &mut warnings)?;
    {
        // The upgrade also applies `<defaults>` blocks, which OpenSim honours at every version.
        let notes = crate::upgrade::upgrade_model(&mut model_el, version).map_err(|n| {
            OsimError::new(
                ErrorKind::Upgrade,
                label.clone(),
                Some(n.pos),
                "Model",
                format!(
                    "cannot upgrade this version {version} document: {}",
                    n.message
                ),
            )
        })?;
        warnings.extend(notes.into_iter().map(|n| Warning {
            pos: Some(n.pos),
            element: String::new(),
            message: n.message,
        }));
    }
    if version > 40600 {
        warnings.push(Warning {
            pos: None,
            element: String::new(),
            message: format!(
                "document version {version} is newer than 40600 (OpenSim 4.6); reading it as 4.6"
            ),
        });
    }
    let mut r = Reader::new(&label, opts, version);
    r.warnings = warnings;
    let seen = crate::node::Seen::default();
    let root = Node::root(&model_el, &label, "Model", &seen);
    let outcome = r.read_model(&root);
    if outcome.is_ok() {
        r.warn_unread_properties();
    }
    r.finish(outcome)
}

/// Replaces every object element carrying a `file="x.xml"` attribute by the object stored in that
/// file (OpenSim's `Object::updateFromXMLNode`): the included document's root (or the first child
/// of its `<OpenSimDocument>`) must have the same tag. Files resolve against the model's folder.
/// Positions inside included objects refer to the included file (a warning says so).
fn expand_includes(
    el: &mut Element,
    opts: &ReadOptions,
    file: &str,
    path: &str,
    depth: usize,
    warnings: &mut Vec<Warning>,
) -> Res<()> {
    const MAX_DEPTH: usize = 8;
    let here =
        |el: &Element, kind, msg: String| OsimError::new(kind, file, Some(el.pos), path, msg);
    if let Some(inc) = el
        .attr("file")
        .map(str::trim)
        .filter(|f| !f.is_empty())
        .map(String::from)
    {
        if depth >= MAX_DEPTH {
            return Err(here(
                el,
                ErrorKind::InvalidValue,
                format!("file= includes nested deeper than {MAX_DEPTH} (a cycle?)"),
            ));
        }
        let target = match &opts.folder {
            Some(d) => d.join(&inc),
            None => PathBuf::from(&inc),
        };
        let bytes = std::fs::read(&target).map_err(|e| {
            here(
                el,
                ErrorKind::MissingFile,
                format!(
                    "<{} file=\"{inc}\">: cannot read {}: {e}",
                    el.name,
                    target.display()
                ),
            )
        })?;
        let sub = crate::xml::parse(&bytes, &target)?;
        let obj = if sub.root.name == el.name {
            sub.root
        } else if sub.root.name == "OpenSimDocument" {
            sub.root.children.into_iter().next().ok_or_else(|| {
                here(
                    el,
                    ErrorKind::InvalidValue,
                    format!("{} holds no object", target.display()),
                )
            })?
        } else {
            sub.root
        };
        if obj.name != el.name {
            return Err(here(
                el,
                ErrorKind::InvalidValue,
                format!(
                    "<{} file=\"{inc}\"> refers to a file holding <{}>, expected <{}>",
                    el.name, obj.name, el.name
                ),
            ));
        }
        warnings.push(Warning {
            pos: Some(el.pos),
            element: path.to_string(),
            message: format!(
                "<{}> read from {} (positions inside it refer to that file)",
                el.name,
                target.display()
            ),
        });
        let name = el.attr("name").map(String::from);
        el.children = obj.children;
        el.text = obj.text;
        el.attributes.retain(|(k, _)| k != "file");
        for (k, v) in obj.attributes {
            if k != "file" && el.attr(&k).is_none() {
                el.attributes.push((k, v));
            }
        }
        if let Some(n) = name {
            el.set_attr("name", n);
        }
        return expand_includes(el, opts, file, path, depth + 1, warnings);
    }
    // Typing recurses over the tree; bound the nesting so hostile input cannot exhaust the stack.
    const MAX_NESTING: usize = 256;
    if !el.children.is_empty() && path.matches('/').count() >= MAX_NESTING {
        return Err(here(
            el,
            ErrorKind::InvalidValue,
            format!(
                "elements nested deeper than {MAX_NESTING} levels; no OpenSim model is that deep"
            ),
        ));
    }
    for c in &mut el.children {
        let seg = match c.attr("name") {
            Some(n) if !n.is_empty() && !c.name.ends_with("Set") => {
                format!("{path}/{}[{n}]", c.name)
            }
            _ => format!("{path}/{}", c.name),
        };
        expand_includes(c, opts, file, &seg, depth, warnings)?;
    }
    Ok(())
}

/// Finds the `<Model>` element and the document version.
fn model_element(root: Element, file: &str) -> Res<(Element, u32)> {
    let node_err =
        |pos, msg: String| OsimError::new(ErrorKind::NotAModel, file, Some(pos), "", msg);
    match root.name.as_str() {
        "Model" => Ok((root, 10500)),
        "OpenSimDocument" => {
            let version = match root.attr("Version") {
                None => 10500,
                Some(v) => v.trim().parse::<u32>().map_err(|_| {
                    node_err(
                        root.pos,
                        format!("OpenSimDocument Version must be an integer such as 40000, found {v:?}"),
                    )
                })?,
            };
            let pos = root.pos;
            let first = root.children.into_iter().next();
            match first {
                Some(m) if m.name == "Model" => Ok((m, version)),
                Some(other) => Err(node_err(
                    other.pos,
                    format!("expected <Model> inside <OpenSimDocument>, found <{}>", other.name),
                )),
                None => Err(node_err(pos, "<OpenSimDocument> holds no <Model>".into())),
            }
        }
        other => Err(node_err(
            root.pos,
            format!("not an OpenSim model: the root element is <{other}>, expected <OpenSimDocument> or <Model>"),
        )),
    }
}

/// What a registered component path names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Comp {
    Frame(FrameRef),
    Joint(usize),
    Coordinate(usize),
    Force(usize),
    Contact(usize),
    Marker(usize),
    Constraint(usize),
    Controller(usize),
}

impl Comp {
    fn describe(self) -> &'static str {
        match self {
            Comp::Frame(_) => "a frame",
            Comp::Joint(_) => "a joint",
            Comp::Coordinate(_) => "a coordinate",
            Comp::Force(_) => "a force",
            Comp::Contact(_) => "contact geometry",
            Comp::Marker(_) => "a marker",
            Comp::Constraint(_) => "a constraint",
            Comp::Controller(_) => "a controller",
        }
    }
}

/// Joins a socket value to its owner's path: absolute values start at the root, relative ones at
/// the owner; `.` and `..` are honoured. `None` if `..` climbs above the root.
pub(crate) fn join_path(owner: &str, value: &str) -> Option<String> {
    let mut parts: Vec<&str> = if value.starts_with('/') {
        Vec::new()
    } else {
        owner.split('/').filter(|s| !s.is_empty()).collect()
    };
    for seg in value.split('/') {
        match seg {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            s => parts.push(s),
        }
    }
    Some(format!("/{}", parts.join("/")))
}

/// Tags of display-only elements: known, ignored.
pub(crate) const DISPLAY_TAGS: &[&str] = &[
    "Appearance",
    "FrameGeometry",
    "Mesh",
    "ModelVisualPreferences",
    "SurfaceProperties",
    "VisibleObject",
    "DisplayGeometry",
    "GeometrySet",
    "ModelDisplayHints",
    "Brick",
    "Sphere",
    "Cylinder",
    "Ellipsoid",
    "Cone",
    "Arrow",
    "Line",
    "Torus",
    "LineGeometry",
];

/// Properties OpenSim has that do not affect what the reader types (display, documentation,
/// legacy labels): never warned about.
const IGNORED_PROPERTIES: &[&str] = &[
    "attached_geometry",
    "frame_geometry",
    "components",
    "groups",
    "motion_type",
    "visible",
    "display_preference",
    "color",
    "opacity",
    "scale_factors",
    "force_visual_scale",
    "moment_visual_scale",
    "visual_aspect_ratio",
    "default_color",
    "authors",
    "references",
];

/// Capitalized property names (legacy spellings) that are properties, not objects.
/// Whether a child element is a component (an object) rather than a property: OpenSim object
/// tags are capitalized type names and carry a `name` or children of their own. A capitalized
/// leaf without a name (`<Vmax>10</Vmax>`, `<FmaxTendonStrain>0.033</FmaxTendonStrain>` in 3.x
/// files) is a property, which OpenSim ignores when unknown: handsim warns instead of failing.
fn object_like(c: &Node) -> bool {
    c.tag()
        .chars()
        .next()
        .is_some_and(|ch| ch.is_ascii_uppercase())
        && (c.children().next().is_some() || !c.name().is_empty())
}

const LEGACY_CAPITALIZED: &[&str] = &[
    "FmaxTendonStrain",
    "FmaxMuscleStrain",
    "KshapeActive",
    "KshapePassive",
    "Af",
    "Flen",
];

/// The typing state.
pub(crate) struct Reader<'a> {
    pub file: &'a str,
    pub opts: &'a ReadOptions,
    pub reg: HashMap<String, Comp>,
    pub coord_by_name: HashMap<String, usize>,
    pub m: Model,
    pub unsupported: Vec<Unsupported>,
    pub warnings: Vec<Warning>,
    /// Names of wrap objects skipped as unsupported (PathWraps onto them are dropped).
    pub skipped_wraps: Vec<String>,
    /// Every component element that was typed (their unread properties are warned about).
    typed: Vec<Node<'a>>,
}

impl<'a> Reader<'a> {
    fn new(file: &'a str, opts: &'a ReadOptions, version: u32) -> Self {
        Reader {
            file,
            opts,
            reg: HashMap::new(),
            coord_by_name: HashMap::new(),
            m: Model {
                name: String::new(),
                document_version: version,
                credits: String::new(),
                publications: String::new(),
                length_units: "meters".into(),
                force_units: "N".into(),
                gravity: [0.0, -9.80665, 0.0],
                assembly_accuracy: 1e-9,
                ground: Ground {
                    name: "ground".into(),
                    meshes: Vec::new(),
                    wrap_objects: Vec::new(),
                },
                bodies: Vec::new(),
                offset_frames: Vec::new(),
                joints: Vec::new(),
                coordinates: Vec::new(),
                wrap_objects: Vec::new(),
                constraints: Vec::new(),
                forces: Vec::new(),
                markers: Vec::new(),
                contact_geometry: Vec::new(),
                controllers: Vec::new(),
                folder: opts.folder.clone(),
            },
            unsupported: Vec::new(),
            warnings: Vec::new(),
            skipped_wraps: Vec::new(),
            typed: Vec::new(),
        }
    }

    /// Turns the typing outcome into the report or the error to return.
    fn finish(mut self, outcome: Res<()>) -> Result<ReadReport, OsimError> {
        self.unsupported.sort_by_key(|u| u.pos);
        let unsupported_error = |list: &[Unsupported]| {
            let mut msg = format!(
                "{} unsupported component{} (use --allow-unsupported / ReadOptions::allow_unsupported to skip them):",
                list.len(),
                if list.len() == 1 { "" } else { "s" }
            );
            for u in list {
                msg.push_str(&format!(
                    "\n  {}:{}: <{}{}> at {}; expected {}",
                    self.file,
                    u.pos,
                    u.type_name,
                    if u.name.is_empty() {
                        String::new()
                    } else {
                        format!(" name=\"{}\"", u.name)
                    },
                    u.element,
                    u.expected
                ));
            }
            let first = list.first();
            let mut e = OsimError::new(
                ErrorKind::Unsupported,
                self.file,
                first.map(|u| u.pos),
                first.map_or(String::new(), |u| u.element.clone()),
                msg,
            );
            e.unsupported = list.to_vec();
            e
        };
        match outcome {
            Err(mut e) => {
                if !self.unsupported.is_empty() {
                    if !self.opts.allow_unsupported {
                        return Err(unsupported_error(&self.unsupported));
                    }
                    let names: Vec<String> = self
                        .unsupported
                        .iter()
                        .map(|u| format!("{}[{}]", u.type_name, u.name))
                        .collect();
                    e.message.push_str(&format!(
                        " (note: these unsupported components were skipped: {})",
                        names.join(", ")
                    ));
                }
                Err(e)
            }
            Ok(()) => {
                if !self.unsupported.is_empty() && !self.opts.allow_unsupported {
                    return Err(unsupported_error(&self.unsupported));
                }
                Ok(ReadReport {
                    model: self.m,
                    unsupported: self.unsupported,
                    warnings: self.warnings,
                })
            }
        }
    }

    /// Records an unsupported component.
    pub fn unsupported(&mut self, node: &Node, expected: &str) {
        let pos = node.pos();
        if self
            .unsupported
            .iter()
            .any(|u| u.pos == pos && u.type_name == node.tag())
        {
            return;
        }
        self.unsupported.push(Unsupported {
            type_name: node.tag().to_string(),
            name: node.name().to_string(),
            element: node.path.clone(),
            pos: node.pos(),
            expected: expected.to_string(),
        });
    }

    /// Records a warning at `node`.
    pub fn warn(&mut self, node: &Node, message: impl Into<String>) {
        self.warnings.push(Warning {
            pos: Some(node.pos()),
            element: node.path.clone(),
            message: message.into(),
        });
    }

    /// Reports capitalized children (object-like tags) of a component that are neither in
    /// `known`, display-only, nor functions.
    pub fn check_children(&mut self, node: &Node<'a>, known: &[&str], what: &str) {
        self.typed.push(node.clone());
        for c in node.children() {
            let tag = c.tag();
            if object_like(&c)
                && !known.contains(&tag)
                && !DISPLAY_TAGS.contains(&tag)
                && !function::is_function_tag(tag)
            {
                self.unsupported(&c, &format!("only the properties of {what}"));
            }
        }
    }

    /// Warns about property elements of typed components that nothing read: OpenSim ignores
    /// unknown properties silently, so a misspelt property would otherwise go unnoticed.
    fn warn_unread_properties(&mut self) {
        let typed = std::mem::take(&mut self.typed);
        for node in &typed {
            for c in node.children() {
                let tag = c.tag();
                if c.is_seen()
                    || IGNORED_PROPERTIES.contains(&tag)
                    || (object_like(&c) && !LEGACY_CAPITALIZED.contains(&tag))
                {
                    continue;
                }
                self.warn(
                    &c,
                    format!(
                        "<{tag}> is not a property handsim reads for <{}>; ignored (OpenSim ignores unknown \
                         properties too; check the spelling)",
                        node.tag()
                    ),
                );
            }
        }
    }

    /// Registers `path` → `comp`; a second registration of the same path is a duplicate name.
    pub fn register(&mut self, node: &Node, path: &str, comp: Comp) -> Res<()> {
        if let Some(prev) = self.reg.insert(path.to_string(), comp) {
            self.reg.insert(path.to_string(), prev);
            let name = path.rsplit('/').next().unwrap_or(path);
            return Err(node.err(
                ErrorKind::DuplicateName,
                format!(
                    "duplicate name {name:?}: {path} already names {}; names must be unique among siblings \
                     (OpenSim would silently rename this one, making references ambiguous)",
                    prev.describe()
                ),
            ));
        }
        Ok(())
    }

    /// The component name of `node`, required non-empty.
    pub fn comp_name(&self, node: &Node) -> Res<String> {
        let n = node.name().trim();
        if n.is_empty() {
            return Err(node.err(
                ErrorKind::MissingProperty,
                format!(
                    "<{}> has no name attribute; every component needs a name",
                    node.tag()
                ),
            ));
        }
        Ok(n.to_string())
    }

    /// Resolves the socket property `tag` of `owner` (whose component path is `owner_path`).
    /// `Ok(None)` if the socket is absent or empty.
    pub fn socket<'n>(
        &self,
        owner: &Node<'n>,
        owner_path: &str,
        tag: &str,
    ) -> Res<Option<(Comp, Node<'n>)>> {
        let Some(s) = owner.child(tag) else {
            return Ok(None);
        };
        let value = s.text();
        if value.is_empty() {
            return Ok(None);
        }
        let comp = self.resolve_path(&s, owner_path, value)?;
        Ok(Some((comp, s)))
    }

    /// Resolves one path value relative to `owner_path`.
    pub fn resolve_path(&self, at: &Node, owner_path: &str, value: &str) -> Res<Comp> {
        let full = join_path(owner_path, value);
        if let Some(c) = full.as_ref().and_then(|p| self.reg.get(p)) {
            return Ok(*c);
        }
        Err(at.err(
            ErrorKind::DanglingReference,
            format!(
                "{value:?} names no component (resolved {} from the owner {owner_path}){}",
                full.as_deref()
                    .map_or("above the model root".to_string(), |p| format!("to {p}")),
                self.suggest(value)
            ),
        ))
    }

    /// A hint naming registered paths that end like `value`.
    fn suggest(&self, value: &str) -> String {
        let last = value.rsplit('/').next().unwrap_or(value);
        if last.is_empty() || last == ".." || last == "." {
            return String::new();
        }
        let mut hits: Vec<&String> = self
            .reg
            .keys()
            .filter(|k| k.rsplit('/').next() == Some(last))
            .collect();
        hits.sort();
        hits.truncate(3);
        if hits.is_empty() {
            String::new()
        } else {
            format!(
                "; did you mean {}?",
                hits.iter()
                    .map(|h| h.as_str())
                    .collect::<Vec<_>>()
                    .join(" or ")
            )
        }
    }

    /// A required frame socket.
    pub fn frame_socket(&self, owner: &Node, owner_path: &str, tag: &str) -> Res<FrameRef> {
        match self.socket(owner, owner_path, tag)? {
            Some((Comp::Frame(f), _)) => Ok(f),
            Some((other, s)) => Err(s.err(
                ErrorKind::DanglingReference,
                format!("{:?} names {}, but a frame is required", s.text(), other.describe()),
            )),
            None => Err(owner.err(
                ErrorKind::MissingProperty,
                format!("<{tag}> is missing or empty; it must name a frame (e.g. /bodyset/<body> or /ground)"),
            )),
        }
    }

    /// An optional coordinate socket.
    pub fn coordinate_socket(
        &self,
        owner: &Node,
        owner_path: &str,
        tag: &str,
    ) -> Res<Option<usize>> {
        match self.socket(owner, owner_path, tag)? {
            Some((Comp::Coordinate(c), _)) => Ok(Some(c)),
            Some((other, s)) => Err(s.err(
                ErrorKind::DanglingReference,
                format!(
                    "{:?} names {}, but a coordinate is required",
                    s.text(),
                    other.describe()
                ),
            )),
            None => Ok(None),
        }
    }

    /// A coordinate referenced by name (model-wide).
    pub fn coordinate_by_name(&self, at: &Node, name: &str) -> Res<usize> {
        // Some files use a path here; accept it too.
        if name.contains('/') {
            if let Ok(Comp::Coordinate(c)) = self.resolve_path(at, "/", name) {
                return Ok(c);
            }
        }
        self.coord_by_name.get(name).copied().ok_or_else(|| {
            at.err(
                ErrorKind::DanglingReference,
                format!(
                    "no coordinate named {name:?} in the model (coordinates: {})",
                    list_names(self.m.coordinates.iter().map(|c| c.name.as_str()))
                ),
            )
        })
    }

    /// The required coordinate-name property `tag`.
    pub fn coordinate_prop(&self, owner: &Node, tag: &str) -> Res<usize> {
        let Some(c) = owner.child(tag).filter(|c| !c.text().is_empty()) else {
            return Err(owner.err(
                ErrorKind::MissingProperty,
                format!("<{tag}> is missing or empty; it must name a coordinate"),
            ));
        };
        self.coordinate_by_name(&c, c.text())
    }

    /// Where a relative file resolves, if a folder is known.
    pub fn resolve_file(&self, name: &str) -> PathBuf {
        match &self.opts.folder {
            Some(dir) => dir.join(name),
            None => PathBuf::from(name),
        }
    }

    /// Warns when a display mesh cannot be found (OpenSim also only warns).
    pub fn check_display_mesh(&mut self, node: &Node, name: &str) {
        if !self.opts.check_files || name.is_empty() {
            return;
        }
        let Some(dir) = self.opts.folder.clone() else {
            return;
        };
        let found = [dir.join(name), dir.join("Geometry").join(name)]
            .iter()
            .any(|p| p.is_file());
        if !found {
            self.warn(
                node,
                format!(
                    "display mesh {name:?} not found in {} or its Geometry folder (display only; ignored)",
                    dir.display()
                ),
            );
        }
    }

    /// The whole `<Model>`.
    fn read_model(&mut self, model: &Node<'a>) -> Res<()> {
        self.m.name = model.name().to_string();
        // String properties as OpenSim reads them: whitespace runs condensed to one space;
        // absent ⇒ the constructed default, present but empty ⇒ "".
        let text_or = |tag: &str, default: &str| {
            model
                .child(tag)
                .map_or(default.to_string(), |c| condense(c.text()))
        };
        self.m.credits = text_or(
            "credits",
            "Frank Anderson, Peter Loan, Ayman Habib, Ajay Seth, Michael Sherman",
        );
        self.m.publications = text_or("publications", "List of publications related to model...");
        self.m.length_units = text_or("length_units", "meters");
        self.m.force_units = text_or("force_units", "N");
        self.m.gravity = model.vec_or("gravity", [0.0, -9.80665, 0.0])?;
        self.m.assembly_accuracy = model.f64_or("assembly_accuracy", 1e-9)?;
        self.check_children(
            model,
            &[
                "Ground",
                "BodySet",
                "JointSet",
                "ConstraintSet",
                "ForceSet",
                "MarkerSet",
                "ContactGeometrySet",
                "ControllerSet",
                "ProbeSet",
                "ComponentSet",
            ],
            "Model",
        );
        // Every unsupported type in the sets, before typing can stop at another error.
        self.prescan_unsupported(model);
        // Pass 1: frames.
        self.read_frames(model)?;
        // Pass 2: the rest, in dependency order.
        self.read_joints(model)?;
        self.read_contact_geometry(model)?;
        self.read_constraints(model)?;
        self.read_forces(model)?;
        self.read_markers(model)?;
        self.read_controllers(model)?;
        self.read_probes_and_components(model);
        Ok(())
    }
}

/// The children of a set's `<objects>` list (empty if the set or list is absent).
pub(crate) fn set_objects<'a>(model: &Node<'a>, set_tag: &str) -> Vec<Node<'a>> {
    model
        .child(set_tag)
        .and_then(|s| s.child("objects"))
        .map(|o| o.children().collect())
        .unwrap_or_default()
}

/// Text with every whitespace run replaced by one space and no leading/trailing whitespace (how
/// OpenSim's XML layer returns string property values).
pub(crate) fn condense(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `a, b, c` (at most 12, then `…`).
pub(crate) fn list_names<'b>(names: impl Iterator<Item = &'b str>) -> String {
    let v: Vec<&str> = names.collect();
    if v.is_empty() {
        return "none".into();
    }
    let mut s = v.iter().take(12).copied().collect::<Vec<_>>().join(", ");
    if v.len() > 12 {
        s.push_str(&format!(", … ({} in all)", v.len()));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::join_path;

    #[test]
    fn socket_paths_join_like_opensim() {
        assert_eq!(
            join_path("/jointset/j", "parent_offset").as_deref(),
            Some("/jointset/j/parent_offset")
        );
        assert_eq!(
            join_path("/jointset/j", "/bodyset/b").as_deref(),
            Some("/bodyset/b")
        );
        assert_eq!(join_path("/ground/f", "..").as_deref(), Some("/ground"));
        assert_eq!(
            join_path("/a/b/c", "../../x/./y").as_deref(),
            Some("/a/x/y")
        );
        assert_eq!(join_path("/a", "../.."), None);
    }
}
