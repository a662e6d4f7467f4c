//! A model file's own `PrescribedController` drives a facade forward run (what an exported task
//! relies on): a controller with a `Constant` function gives the run, bit for bit, that of the
//! same constant excitation; a disabled controller does nothing; a second source for one of
//! its actuators is refused naming both. Our finger model, 2 ms runs.

use handsim::Simulator;
use handsim_osim::{Controller, ControllerKind, Function};

fn finger() -> Simulator {
    Simulator::from_file(handsim_testdata::repo_root().join("models/finger/finger.osim")).unwrap()
}

fn with_controller(sim: &Simulator, enabled: bool) -> Simulator {
    sim.with_edits(|m| {
        let fdp = m.force_index("FDP").unwrap();
        let fds = m.force_index("FDS").unwrap();
        m.controllers.push(Controller {
            name: "file_controls".into(),
            enabled,
            actuators: vec![fdp, fds],
            kind: ControllerKind::Prescribed {
                functions: vec![Function::Constant(0.6), Function::Constant(0.25)],
                controls_file: None,
                interpolation_method: None,
            },
        });
    })
    .unwrap()
}

#[test]
fn prescribed_controller_of_the_model_is_a_constant_excitation() {
    let sim = finger();
    let by_file = with_controller(&sim, true)
        .forward()
        .final_time(0.002)
        .run()
        .unwrap();
    let by_run = sim
        .forward()
        .excitation("FDP", 0.6)
        .excitation("FDS", 0.25)
        .final_time(0.002)
        .run()
        .unwrap();
    assert_eq!(by_file.rows().len(), by_run.rows().len());
    for (a, b) in by_file.rows().iter().zip(by_run.rows()) {
        assert_eq!((a.time, &a.q, &a.u, &a.z), (b.time, &b.q, &b.u, &b.z));
    }
    let none = sim.forward().final_time(0.002).run().unwrap();
    assert_ne!(
        none.rows().last().unwrap().q,
        by_file.rows().last().unwrap().q,
        "the controller changed nothing"
    );

    let disabled = with_controller(&sim, false)
        .forward()
        .final_time(0.002)
        .run()
        .unwrap();
    for (a, b) in disabled.rows().iter().zip(none.rows()) {
        assert_eq!((a.time, &a.q, &a.u), (b.time, &b.q, &b.u));
    }
}

#[test]
fn a_second_source_for_a_controlled_actuator_is_refused() {
    let sim = with_controller(&finger(), true);
    let e = match sim.forward().excitation("FDP", 0.1).final_time(0.001).run() {
        Ok(_) => panic!("a double control must fail"),
        Err(e) => e,
    };
    let m = e.to_string();
    assert!(
        m.contains("\"FDP\"")
            && m.contains("controlled twice")
            && m.contains("PrescribedController"),
        "{m}"
    );
}
