//! `add_elastic_foundation`: an `ElasticFoundationForce` whose stiffness is given or computed
//! from material layers in series (k = 1/Σ hᵢ/Mᵢ, M the plane-strain or confined-compression
//! modulus).
//!
//! With `pairs_with = "<geometry>"` the edit adds one force per other listed geometry instead,
//! `<name>_<geometry>`, holding that geometry and the `pairs_with` one (each with the
//! parameters of its own block). Why: one force holding a dynamometer and twelve skins makes
//! Simbody test every pair, so neighbouring skins of a finger press on each other, and a body's
//! record mixes its contacts; one force per pair (OpenSim practice for hand contact) tests only
//! the pairs with the instrumented surface and gives each body one record per contact.

use handsim_mesh::{elastic_foundation_stiffness, series_stiffness, ElasticMaterial, LayerModulus};
use handsim_osim::{ContactForce, ContactParameters, Force, ForceKind};

use super::editor::Editor;
use crate::error::{ErrorKind, TaskError};
use crate::quantity::Dimension;
use crate::schema::{AddElasticFoundationSpec, ModulusName};
use crate::suggest::suggest;

pub(crate) fn add(
    ed: &mut Editor<'_>,
    spec: &AddElasticFoundationSpec,
) -> Result<Vec<String>, TaskError> {
    // The family name stays free too, so that an output naming it is unambiguous.
    ed.fresh_name(&spec.name, "add_elastic_foundation")?;
    let mut parameters = Vec::new();
    let mut changes = Vec::new();
    for block in &spec.contacts {
        let b = block.get_ref();
        let mut geometry = Vec::new();
        for g in &b.geometry {
            let i = ed
                .model
                .contact_geometry
                .iter()
                .position(|c| &c.name == g.get_ref())
                .ok_or_else(|| {
                    ed.err(
                        ErrorKind::UnknownName,
                        g,
                        format!(
                            "add_elastic_foundation: no contact geometry {:?}{}",
                            g.get_ref(),
                            suggest(
                                g.get_ref(),
                                ed.model.contact_geometry.iter().map(|c| c.name.as_str())
                            )
                        ),
                    )
                })?;
            geometry.push(i);
        }
        let stiffness = match (&b.stiffness, &b.layers) {
            (Some(k), None) => k.get_ref().0,
            (None, Some(layers)) if !layers.is_empty() => {
                let modulus = match b.modulus.unwrap_or(ModulusName::PlaneStrain) {
                    ModulusName::PlaneStrain => LayerModulus::PlaneStrain,
                    ModulusName::ConfinedCompression => LayerModulus::ConfinedCompression,
                };
                let mut k = f64::INFINITY;
                for layer in layers {
                    let Some(mat) = ed.task.materials.get(layer.material.get_ref()) else {
                        return Err(ed.err(
                            ErrorKind::UnknownName,
                            &layer.material,
                            format!(
                                "add_elastic_foundation: no material {:?} in [materials]{}",
                                layer.material.get_ref(),
                                suggest(layer.material.get_ref(), ed.task.materials.keys().map(|s| s.as_str()))
                            ),
                        ));
                    };
                    let m = mat.value.get_ref();
                    let e = m.youngs_modulus.get_ref().si(Dimension::Pressure, &ed.task.at(mat.file, &m.youngs_modulus))?;
                    let material = ElasticMaterial { youngs_modulus: e, poissons_ratio: m.poissons_ratio.get_ref().0 };
                    let h = ed.si(&layer.thickness, Dimension::Length)?;
                    let kl = elastic_foundation_stiffness(&material, modulus, h)
                        .map_err(|e| ed.err(ErrorKind::InvalidValue, &layer.material, format!("add_elastic_foundation: {e}")))?;
                    k = series_stiffness(k, kl);
                }
                k
            }
            _ => {
                return Err(ed.err(
                    ErrorKind::Schema,
                    block,
                    "add_elastic_foundation: each contact block needs exactly one of `stiffness` (N/m^3) or `layers`",
                ))
            }
        };
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(ed.err(
                ErrorKind::InvalidValue,
                block,
                format!(
                    "add_elastic_foundation: stiffness {stiffness} N/m^3 must be finite and > 0"
                ),
            ));
        }
        let f = |x: Option<crate::quantity::Number>| x.map_or(0.0, |n| n.0);
        changes.push(format!(
            "contact block [{}]: stiffness {stiffness} N/m^3",
            b.geometry
                .iter()
                .map(|g| g.get_ref().as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
        parameters.push(ContactParameters {
            geometry,
            stiffness,
            dissipation: f(b.dissipation),
            static_friction: f(b.static_friction),
            dynamic_friction: f(b.dynamic_friction),
            viscous_friction: f(b.viscous_friction),
        });
    }
    let transition_velocity = spec
        .transition_velocity
        .as_ref()
        .map_or(0.01, |v| v.get_ref().0);
    let Some(partner) = &spec.pairs_with else {
        push_force(
            ed,
            spec.name.get_ref().clone(),
            transition_velocity,
            parameters,
        );
        changes.insert(
            0,
            format!("added ElasticFoundationForce {}", spec.name.get_ref()),
        );
        return Ok(changes);
    };
    let partner_block = parameters
        .iter()
        .position(|p| {
            p.geometry
                .iter()
                .any(|&g| &ed.model.contact_geometry[g].name == partner.get_ref())
        })
        .ok_or_else(|| {
            ed.err(
                ErrorKind::UnknownName,
                partner,
                format!(
                    "add_elastic_foundation: pairs_with {:?} is not listed in any contact block",
                    partner.get_ref()
                ),
            )
        })?;
    let p = parameters[partner_block]
        .geometry
        .iter()
        .copied()
        .find(|&g| &ed.model.contact_geometry[g].name == partner.get_ref())
        .expect("found above");
    let mut added = Vec::new();
    for (b, block) in parameters.iter().enumerate() {
        for &g in block.geometry.iter().filter(|&&g| g != p) {
            let name = format!(
                "{}_{}",
                spec.name.get_ref(),
                ed.model.contact_geometry[g].name
            );
            ed.fresh_name(
                &toml::Spanned::new(spec.name.span(), name.clone()),
                "add_elastic_foundation",
            )?;
            let pair = if b == partner_block {
                vec![ContactParameters {
                    geometry: vec![p, g],
                    ..block.clone()
                }]
            } else {
                let other = ContactParameters {
                    geometry: vec![p],
                    ..parameters[partner_block].clone()
                };
                let own = ContactParameters {
                    geometry: vec![g],
                    ..block.clone()
                };
                vec![other, own]
            };
            push_force(ed, name.clone(), transition_velocity, pair);
            added.push(name);
        }
    }
    changes.insert(
        0,
        format!(
            "added {} ElasticFoundationForces pairing {:?} with each other surface: {}",
            added.len(),
            partner.get_ref(),
            added.join(", ")
        ),
    );
    Ok(changes)
}

fn push_force(
    ed: &mut Editor<'_>,
    name: String,
    transition_velocity: f64,
    parameters: Vec<ContactParameters>,
) {
    ed.model.forces.push(Force {
        name,
        applies_force: true,
        kind: ForceKind::ElasticFoundation(ContactForce {
            transition_velocity,
            parameters,
        }),
    });
}
