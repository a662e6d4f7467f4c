//! Offset frames renumbered into the order the reader numbers them, so that a model built by
//! edits (which append frames at the end of [`Model::offset_frames`]) reads back from its
//! written file as an *equal* model, not merely an equivalent one.

use crate::force::ForceKind;
use crate::frame_ref::FrameRef;
use crate::model::Model;
use crate::path::GeometryPath;

use super::frames::frames_owned_by;

/// A copy of `model` whose offset frames are in reader order: those under ground, under each
/// body, the model's own, the `ComponentSet`'s, then those owned by joints, constraints and
/// forces; each followed by the frames nested in it. Every [`FrameRef::Offset`] is renumbered.
/// Frames whose owner is not a component of the model keep their relative order at the end
/// (the writer does not write them).
pub fn with_reader_frame_order(model: &Model) -> Model {
    let mut order: Vec<usize> = Vec::with_capacity(model.offset_frames.len());
    let visit_owner = |owner: &str, listed: &[usize], order: &mut Vec<usize>| {
        let owned = frames_owned_by(model, owner);
        // A joint, constraint or bushing lists its `frames` before any `components`.
        let (first, rest): (Vec<usize>, Vec<usize>) =
            owned.into_iter().partition(|i| listed.contains(i));
        for i in first.into_iter().chain(rest) {
            push_nested(model, i, order);
        }
    };
    visit_owner("/ground", &[], &mut order);
    for b in &model.bodies {
        visit_owner(&format!("/bodyset/{}", b.name), &[], &mut order);
    }
    visit_owner("", &[], &mut order);
    visit_owner("/componentset", &[], &mut order);
    for j in &model.joints {
        visit_owner(&format!("/jointset/{}", j.name), &j.frames, &mut order);
    }
    for c in &model.constraints {
        let listed = match &c.kind {
            crate::constraint::ConstraintKind::Weld { frames, .. } => frames.as_slice(),
            _ => &[],
        };
        visit_owner(&format!("/constraintset/{}", c.name), listed, &mut order);
    }
    for f in &model.forces {
        let listed = match &f.kind {
            ForceKind::FunctionBasedBushing(b) => b.frames.as_slice(),
            _ => &[],
        };
        visit_owner(&format!("/forceset/{}", f.name), listed, &mut order);
    }
    for i in 0..model.offset_frames.len() {
        if !order.contains(&i) {
            order.push(i);
        }
    }
    // new_index[old] = position of old in `order`.
    let mut new_index = vec![0; order.len()];
    for (new, &old) in order.iter().enumerate() {
        if let Some(slot) = new_index.get_mut(old) {
            *slot = new;
        }
    }
    let mut m = model.clone();
    m.offset_frames = order
        .iter()
        .filter_map(|&old| model.offset_frames.get(old).cloned())
        .collect();
    renumber(&mut m, &new_index);
    m
}

/// Frame `i`, then the frames nested in it (depth first, table order).
fn push_nested(model: &Model, i: usize, order: &mut Vec<usize>) {
    if order.contains(&i) {
        return;
    }
    order.push(i);
    if let Some(f) = model.offset_frames.get(i) {
        for k in frames_owned_by(model, &f.path) {
            push_nested(model, k, order);
        }
    }
}

/// Rewrites every offset-frame index of `m` through `new_index`.
fn renumber(m: &mut Model, new_index: &[usize]) {
    let map = |i: usize| new_index.get(i).copied().unwrap_or(i);
    let fr = |f: &mut FrameRef| {
        if let FrameRef::Offset(i) = f {
            *i = map(*i);
        }
    };
    let path = |p: &mut GeometryPath| {
        for pt in &mut p.points {
            fr(&mut pt.frame);
        }
    };
    for f in &mut m.offset_frames {
        fr(&mut f.parent);
    }
    for j in &mut m.joints {
        fr(&mut j.parent);
        fr(&mut j.child);
        j.frames.iter_mut().for_each(|i| *i = map(*i));
    }
    for w in &mut m.wrap_objects {
        fr(&mut w.frame);
    }
    for c in &mut m.constraints {
        match &mut c.kind {
            crate::constraint::ConstraintKind::Weld {
                frame1,
                frame2,
                frames,
            } => {
                fr(frame1);
                fr(frame2);
                frames.iter_mut().for_each(|i| *i = map(*i));
            }
            crate::constraint::ConstraintKind::Point { body1, body2, .. } => {
                fr(body1);
                fr(body2);
            }
            crate::constraint::ConstraintKind::CoordinateCoupler { .. } => {}
        }
    }
    for f in &mut m.forces {
        match &mut f.kind {
            ForceKind::FunctionBasedBushing(b) => {
                fr(&mut b.frame1);
                fr(&mut b.frame2);
                b.frames.iter_mut().for_each(|i| *i = map(*i));
            }
            ForceKind::TorqueActuator(a) => {
                fr(&mut a.body_a);
                fr(&mut a.body_b);
            }
            ForceKind::Millard2012(mu) => path(&mut mu.muscle.path),
            ForceKind::Thelen2003(mu) => path(&mut mu.muscle.path),
            ForceKind::Schutte1993(mu) => path(&mut mu.muscle.path),
            ForceKind::Delp1990(mu) => path(&mut mu.muscle.path),
            ForceKind::Ligament(l) => path(&mut l.path),
            ForceKind::PathActuator(a) => path(&mut a.path),
            ForceKind::CoordinateLimit(_)
            | ForceKind::ExpressionBasedCoordinate(_)
            | ForceKind::CoordinateActuator(_)
            | ForceKind::PointActuator(_)
            | ForceKind::HuntCrossley(_)
            | ForceKind::ElasticFoundation(_) => {}
        }
    }
    for mk in &mut m.markers {
        fr(&mut mk.frame);
    }
    for g in &mut m.contact_geometry {
        fr(&mut g.frame);
    }
}
