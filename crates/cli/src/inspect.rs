//! `handsim inspect`: a summary of a model, as text or as JSON (`handsim.inspect/1`).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use handsim_osim::{
    ConstraintKind, ContactShape, ForceKind, FrameRef, Model, MotionType, ReadOptions, ReadReport,
};
use serde_json::{json, Value};

/// The JSON schema identifier; bump the number on any incompatible change.
pub const SCHEMA: &str = "handsim.inspect/1";

/// Reads `path` and prints its summary.
pub fn run(path: &Path, as_json: bool, allow_unsupported: bool) -> Result<(), String> {
    let options = ReadOptions {
        allow_unsupported,
        ..ReadOptions::default()
    };
    let report = handsim_osim::read(path, &options).map_err(|e| e.to_string())?;
    let summary = summarize(path, &report);
    if as_json {
        let text = serde_json::to_string_pretty(&summary)
            .map_err(|e| format!("cannot write JSON: {e}"))?;
        println!("{text}");
    } else {
        print!("{}", human(&summary));
    }
    Ok(())
}

fn motion_name(m: MotionType) -> &'static str {
    match m {
        MotionType::Rotational => "Rotational",
        MotionType::Translational => "Translational",
        MotionType::Coupled => "Coupled",
    }
}

fn tally<'a>(it: impl Iterator<Item = &'a str>) -> BTreeMap<String, usize> {
    let mut m = BTreeMap::new();
    for s in it {
        *m.entry(s.to_string()).or_insert(0) += 1;
    }
    m
}

fn frame(m: &Model, f: FrameRef) -> String {
    m.frame_path(f)
}

/// The summary as a JSON value (schema [`SCHEMA`]).
pub fn summarize(path: &Path, report: &ReadReport) -> Value {
    let m = &report.model;
    let coord_names = |pred: &dyn Fn(&handsim_osim::Coordinate) -> bool| -> Vec<&str> {
        m.coordinates
            .iter()
            .filter(|c| pred(c))
            .map(|c| c.name.as_str())
            .collect()
    };
    let muscles: Vec<Value> = m
        .forces
        .iter()
        .filter_map(|f| {
            let mu = f.muscle()?;
            Some(json!({
                "name": f.name,
                "type": f.type_name(),
                "max_isometric_force": mu.max_isometric_force,
                "optimal_fiber_length": mu.optimal_fiber_length,
                "tendon_slack_length": mu.tendon_slack_length,
                "pennation_angle_at_optimal": mu.pennation_angle_at_optimal,
                "ignore_tendon_compliance": mu.ignore_tendon_compliance,
                "path_points": mu.path.points.len(),
                "path_wraps": mu.path.wraps.len(),
            }))
        })
        .collect();
    let path_points = tally(
        m.forces
            .iter()
            .filter_map(|f| f.path())
            .flat_map(|p| p.points.iter().map(|pt| pt.kind.type_name())),
    );
    json!({
        "schema": SCHEMA,
        "file": path.display().to_string(),
        "model": {
            "name": m.name,
            "document_version": m.document_version,
            "gravity": m.gravity,
            "length_units": m.length_units,
            "force_units": m.force_units,
        },
        "counts": {
            "bodies": m.bodies.len(),
            "offset_frames": m.offset_frames.len(),
            "joints": m.joints.len(),
            "coordinates": m.coordinates.len(),
            "constraints": m.constraints.len(),
            "forces": m.forces.len(),
            "muscles": muscles.len(),
            "path_points": path_points.values().sum::<usize>(),
            "wrap_objects": m.wrap_objects.len(),
            "contact_geometry": m.contact_geometry.len(),
            "markers": m.markers.len(),
            "controllers": m.controllers.len(),
            "unsupported": report.unsupported.len(),
            "warnings": report.warnings.len(),
        },
        "bodies": m.bodies.iter().map(|b| json!({
            "name": b.name,
            "mass": b.mass,
            "mass_center": b.mass_center,
            "inertia": b.inertia,
            "meshes": b.meshes,
        })).collect::<Vec<_>>(),
        "joints": {
            "by_type": tally(m.joints.iter().map(|j| j.kind.type_name())),
            "list": m.joints.iter().map(|j| json!({
                "name": j.name,
                "type": j.kind.type_name(),
                "parent": frame(m, j.parent),
                "child": frame(m, j.child),
                "coordinates": j.coordinates.iter()
                    .filter_map(|&c| m.coordinates.get(c).map(|c| c.name.as_str()))
                    .collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        },
        "coordinates": {
            "count": m.coordinates.len(),
            "locked": coord_names(&|c| c.locked),
            "clamped": coord_names(&|c| c.clamped),
            "prescribed": coord_names(&|c| c.is_prescribed()),
            "motion_types": tally(m.coordinates.iter().map(|c| motion_name(c.motion_type))),
            "list": m.coordinates.iter().map(|c| json!({
                "name": c.name,
                "joint": m.joints.get(c.joint).map_or("", |j| j.name.as_str()),
                "motion_type": motion_name(c.motion_type),
                "default_value": c.default_value,
                "range": c.range,
                "clamped": c.clamped,
                "locked": c.locked,
                "prescribed": c.is_prescribed(),
            })).collect::<Vec<_>>(),
        },
        "constraints": {
            "by_type": tally(m.constraints.iter().map(|c| c.kind.type_name())),
            "list": m.constraints.iter().map(|c| {
                let mut v = json!({
                    "name": c.name,
                    "type": c.kind.type_name(),
                    "enforced": c.is_enforced,
                });
                if let ConstraintKind::CoordinateCoupler { independent, dependent, .. } = &c.kind {
                    v["independent"] = json!(independent.iter()
                        .filter_map(|&i| m.coordinates.get(i).map(|c| c.name.as_str()))
                        .collect::<Vec<_>>());
                    v["dependent"] = json!(m.coordinates.get(*dependent).map_or("", |c| c.name.as_str()));
                }
                v
            }).collect::<Vec<_>>(),
        },
        "forces": {
            "by_type": tally(m.forces.iter().map(|f| f.type_name())),
            "list": m.forces.iter().map(|f| json!({
                "name": f.name,
                "type": f.type_name(),
                "applies_force": f.applies_force,
            })).collect::<Vec<_>>(),
        },
        "muscles": muscles,
        "path_points": path_points,
        "wrap_objects": {
            "by_type": tally(m.wrap_objects.iter().map(|w| w.shape.type_name())),
            "list": m.wrap_objects.iter().map(|w| json!({
                "name": w.name,
                "type": w.shape.type_name(),
                "frame": frame(m, w.frame),
                "active": w.active,
            })).collect::<Vec<_>>(),
        },
        "contact_geometry": m.contact_geometry.iter().map(|g| {
            let mut v = json!({
                "name": g.name,
                "type": g.shape.type_name(),
                "frame": frame(m, g.frame),
            });
            match &g.shape {
                ContactShape::Sphere { radius } => v["radius"] = json!(radius),
                ContactShape::Mesh { filename, .. } => v["file"] = json!(filename),
                ContactShape::HalfSpace => {}
            }
            v
        }).collect::<Vec<_>>(),
        "path_actuators": m.forces.iter().filter_map(|f| match &f.kind {
            ForceKind::PathActuator(a) => Some(json!({
                "name": f.name,
                "optimal_force": a.actuator.optimal_force,
                // The defaults ±∞ are not JSON numbers: serde_json writes them as null.
                "min_control": a.actuator.min_control,
                "max_control": a.actuator.max_control,
                "path_points": a.path.points.len(),
                "path_wraps": a.path.wraps.len(),
            })),
            _ => None,
        }).collect::<Vec<_>>(),
        "contact_forces": m.forces.iter().filter_map(|f| match &f.kind {
            ForceKind::HuntCrossley(c) | ForceKind::ElasticFoundation(c) => Some(json!({
                "name": f.name,
                "type": f.type_name(),
                "geometry": c.parameters.iter().flat_map(|p| p.geometry.iter())
                    .filter_map(|&g| m.contact_geometry.get(g).map(|g| g.name.as_str()))
                    .collect::<Vec<_>>(),
            })),
            _ => None,
        }).collect::<Vec<_>>(),
        "markers": m.markers.iter().map(|k| k.name.as_str()).collect::<Vec<_>>(),
        "controllers": m.controllers.iter().map(|c| json!({
            "name": c.name,
            "type": "PrescribedController",
            "enabled": c.enabled,
            "actuators": c.actuators.iter()
                .filter_map(|&a| m.forces.get(a).map(|f| f.name.as_str()))
                .collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "unsupported": report.unsupported.iter().map(|u| json!({
            "type": u.type_name,
            "name": u.name,
            "element": u.element,
            "line": u.pos.line,
            "column": u.pos.col,
            "expected": u.expected,
        })).collect::<Vec<_>>(),
        "warnings": report.warnings.iter().map(|w| json!({
            "message": w.message,
            "element": w.element,
            "line": w.pos.map(|p| p.line),
        })).collect::<Vec<_>>(),
    })
}

fn s(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn by_type(v: &Value) -> String {
    match v.as_object() {
        Some(o) if !o.is_empty() => o
            .iter()
            .map(|(k, n)| format!("{n} {k}"))
            .collect::<Vec<_>>()
            .join(", "),
        _ => "none".into(),
    }
}

fn names(v: &Value) -> String {
    match v.as_array() {
        Some(a) if !a.is_empty() => a.iter().map(s).collect::<Vec<_>>().join(", "),
        _ => "none".into(),
    }
}

/// The summary as readable text.
pub fn human(v: &Value) -> String {
    let mut o = String::new();
    let c = &v["counts"];
    let _ = writeln!(
        o,
        "model      {} ({})",
        s(&v["model"]["name"]),
        s(&v["file"])
    );
    let _ = writeln!(o, "version    {}", v["model"]["document_version"]);
    let _ = writeln!(o, "gravity    {}", v["model"]["gravity"]);
    let _ = writeln!(
        o,
        "bodies     {}: {}",
        c["bodies"],
        names(&json!(v["bodies"]
            .as_array()
            .map(|a| a.iter().map(|b| b["name"].clone()).collect::<Vec<_>>())
            .unwrap_or_default()))
    );
    let _ = writeln!(
        o,
        "joints     {}: {}",
        c["joints"],
        by_type(&v["joints"]["by_type"])
    );
    let co = &v["coordinates"];
    let _ = writeln!(
        o,
        "coordinates {}: {}",
        co["count"],
        by_type(&co["motion_types"])
    );
    let _ = writeln!(o, "  locked     {}", names(&co["locked"]));
    let _ = writeln!(o, "  clamped    {}", names(&co["clamped"]));
    let _ = writeln!(o, "  prescribed {}", names(&co["prescribed"]));
    let _ = writeln!(
        o,
        "constraints {}: {}",
        c["constraints"],
        by_type(&v["constraints"]["by_type"])
    );
    let _ = writeln!(
        o,
        "forces     {}: {}",
        c["forces"],
        by_type(&v["forces"]["by_type"])
    );
    let _ = writeln!(
        o,
        "path points {}: {}",
        c["path_points"],
        by_type(&v["path_points"])
    );
    let _ = writeln!(
        o,
        "wrap objects {}: {}",
        c["wrap_objects"],
        by_type(&v["wrap_objects"]["by_type"])
    );
    let _ = writeln!(o, "contact geometry {}", c["contact_geometry"]);
    for g in v["contact_geometry"].as_array().into_iter().flatten() {
        let _ = writeln!(
            o,
            "  {} {} on {}",
            s(&g["type"]),
            s(&g["name"]),
            s(&g["frame"])
        );
    }
    for f in v["contact_forces"].as_array().into_iter().flatten() {
        let _ = writeln!(
            o,
            "  {} {}: {}",
            s(&f["type"]),
            s(&f["name"]),
            names(&f["geometry"])
        );
    }
    let _ = writeln!(o, "markers    {}", c["markers"]);
    let _ = writeln!(o, "controllers {}", c["controllers"]);
    let muscles = v["muscles"].as_array().cloned().unwrap_or_default();
    if !muscles.is_empty() {
        let _ = writeln!(o, "muscles    {}", muscles.len());
        let _ = writeln!(
            o,
            "  {:<16} {:<30} {:>9} {:>8} {:>8} {:>8} {:>6} {:>4} {:>4}",
            "name", "type", "Fmax [N]", "ofl [m]", "tsl [m]", "penn", "rigid", "pts", "wrap"
        );
        for mu in &muscles {
            let _ = writeln!(
                o,
                "  {:<16} {:<30} {:>9.2} {:>8.4} {:>8.4} {:>8.4} {:>6} {:>4} {:>4}",
                s(&mu["name"]),
                s(&mu["type"]),
                mu["max_isometric_force"].as_f64().unwrap_or(f64::NAN),
                mu["optimal_fiber_length"].as_f64().unwrap_or(f64::NAN),
                mu["tendon_slack_length"].as_f64().unwrap_or(f64::NAN),
                mu["pennation_angle_at_optimal"]
                    .as_f64()
                    .unwrap_or(f64::NAN),
                mu["ignore_tendon_compliance"].as_bool().unwrap_or(false),
                mu["path_points"].as_u64().unwrap_or(0),
                mu["path_wraps"].as_u64().unwrap_or(0),
            );
        }
    }
    let unsupported = v["unsupported"].as_array().cloned().unwrap_or_default();
    if !unsupported.is_empty() {
        let _ = writeln!(o, "unsupported (skipped) {}", unsupported.len());
        for u in &unsupported {
            let _ = writeln!(
                o,
                "  line {}: <{}> {} at {}",
                u["line"],
                s(&u["type"]),
                s(&u["name"]),
                s(&u["element"])
            );
        }
    }
    let warnings = v["warnings"].as_array().cloned().unwrap_or_default();
    if !warnings.is_empty() {
        let _ = writeln!(o, "warnings   {}", warnings.len());
        // Missing display meshes are common (example models ship without them): one line.
        let (meshes, other): (Vec<&Value>, Vec<&Value>) = warnings
            .iter()
            .partition(|w| s(&w["message"]).starts_with("display mesh"));
        if !meshes.is_empty() {
            let _ = writeln!(
                o,
                "  {} display mesh file(s) not found (display only; see --json)",
                meshes.len()
            );
        }
        for w in other.iter().take(20) {
            let _ = writeln!(o, "  line {}: {}", w["line"], s(&w["message"]));
        }
        if other.len() > 20 {
            let _ = writeln!(o, "  … {} more (see --json)", other.len() - 20);
        }
    }
    o
}
