//! The contact-angle outputs measure the droplet's shape on the floor of the
//! sessile case's box (cases.md, case 3): caps seeded at their angle show it
//! at both ends, with their chord as the wetted length; lifted off the floor
//! a droplet wets nothing and shows 180°.

mod common;

use mpldd::observables::Observables;
use mpldd::scene::{Circle, Scene};

/// The sessile scene with its droplet a cap of angle `degrees` of the
/// square's area, its base centred on the floor (the circle's part below the
/// floor is not seeded).
fn cap(degrees: f64) -> (Scene, f64) {
    let theta = degrees.to_radians();
    let radius = cap_radius(degrees, 0.0036);
    let mut scene = common::case("sessile_droplet");
    let droplet = &mut scene.regions[1];
    droplet.rectangle = None;
    droplet.circle = Some(Circle {
        center: [0.2, -radius * theta.cos()],
        radius,
        mode: None,
    });
    (scene, radius)
}

#[test]
fn seeded_caps_show_their_angle_and_chord() {
    for degrees in [60.0_f64, 90.0, 120.0] {
        let (scene, radius) = cap(degrees);
        let spacing = scene.numerics().particle_spacing;
        let o = Observables::measure(&scene.build());
        let chord = 2.0 * radius * degrees.to_radians().sin();
        println!(
            "cap of {degrees}° at δr = {spacing}: wetted {:.4} m (chord {chord:.4}), angles {:.2}° / {:.2}°",
            o.wetted_length, o.contact_angle[0], o.contact_angle[1]
        );
        assert!(
            (o.wetted_length - chord).abs() < 0.5 * spacing,
            "{}",
            o.wetted_length
        );
        for angle in o.contact_angle {
            assert!(
                (angle - degrees).abs() < 3.0,
                "{:?} for {degrees}°",
                o.contact_angle
            );
        }
    }
}

#[test]
fn a_droplet_off_the_floor_wets_nothing() {
    let mut lifted = common::case("sessile_droplet");
    let droplet = lifted.regions[1].rectangle.as_mut().unwrap();
    droplet.min[1] += 0.02;
    droplet.max[1] += 0.02;
    let o = Observables::measure(&lifted.build());
    assert_eq!(o.wetted_length, 0.0);
    assert_eq!(o.contact_angle, [180.0, 180.0]);
}

/// The contact angle model finds the triple line of a cap on the floor at its
/// two ends only, and measures there (θ_curr, from the circle fitted through
/// the interface and carried to the wall) the cap's angle.
#[test]
fn the_triple_line_of_a_cap_shows_its_angle() {
    for degrees in [60.0_f64, 90.0, 120.0] {
        let (mut scene, radius) = cap(degrees);
        let ca = scene.contact_angle.as_mut().unwrap();
        ca.advancing = degrees;
        ca.receding = degrees;
        let mut simulation = scene.build();
        simulation.step(1e-6).unwrap();
        let spacing = simulation.numerics.particle_spacing;
        let reach = simulation.support_radius() + spacing;
        let half_chord = radius * degrees.to_radians().sin();
        let points = &simulation.triple_line().points;
        let mut ends = [0usize; 2];
        let mut worst: f64 = 0.0;
        for p in points {
            let x = simulation.cloud.position[p.index as usize];
            let end = (x[0] > 0.2) as usize;
            let contact = 0.2 + if end == 1 { half_chord } else { -half_chord };
            assert!(
                (x[0] - contact).abs() < reach && x[1] < reach,
                "{degrees}°: a triple point at {x:?}, away from the contact point {contact}"
            );
            ends[end] += 1;
            worst = worst.max((p.current.to_degrees() - degrees).abs());
        }
        println!(
            "cap of {degrees}°: {} triple points ({ends:?} left/right), θ_curr within {worst:.2}°",
            points.len()
        );
        assert!(ends[0] > 0 && ends[1] > 0, "{ends:?}");
        assert!(worst < 3.0, "{degrees}°: θ_curr off by {worst}°");
    }
}

/// The sessile scene at δr = 0.004 with its droplet a cap of `seed`° (or the
/// scene's square), the contact angle model at `angle`° (or off), and μ₂ set.
fn sessile(seed: Option<f64>, angle: Option<f64>, viscosity: f64) -> mpldd::simulation::Simulation {
    sessile_scene(seed, angle, viscosity).build()
}

/// The scene of [`sessile`].
fn sessile_scene(seed: Option<f64>, angle: Option<f64>, viscosity: f64) -> Scene {
    let mut scene = match seed {
        Some(degrees) => cap(degrees).0,
        None => common::case("sessile_droplet"),
    };
    scene.numerics.particle_spacing = Some(0.004);
    scene.fluid2.viscosity = viscosity;
    match angle {
        Some(degrees) => {
            let ca = scene.contact_angle.as_mut().unwrap();
            ca.advancing = degrees;
            ca.receding = degrees;
        }
        None => scene.effects.contact_angle = false,
    }
    scene
}

/// N δr² of the droplet's points as seeded (δr = 0.004): its area.
fn seeded_area(simulation: &mpldd::simulation::Simulation) -> f64 {
    simulation.cloud.count(mpldd::core::points::DISPERSED) as f64 * 0.004 * 0.004
}

/// Runs `simulation` to `time` and measures it there.
fn run_to(simulation: &mut mpldd::simulation::Simulation, time: f64) -> Observables {
    simulation
        .advance_to(time, |_| true)
        .unwrap_or_else(|e| panic!("{e}"));
    Observables::measure(simulation)
}

/// Radius of the circular cap of angle `degrees` and `area`: A = R²(θ − sinθ cosθ).
fn cap_radius(degrees: f64, area: f64) -> f64 {
    let theta = degrees.to_radians();
    (area / (theta - theta.sin() * theta.cos())).sqrt()
}

/// Height and wetted length of the circular cap of angle `degrees` and `area`.
fn cap_shape(degrees: f64, area: f64) -> (f64, f64) {
    let (theta, radius) = (degrees.to_radians(), cap_radius(degrees, area));
    (radius * (1.0 - theta.cos()), 2.0 * radius * theta.sin())
}

/// With surface tension alone the wall is neutral (the interface is
/// continued beyond it as its mirror image in the curvature fit): the square
/// oscillates and keeps the energy budget. Fitting the interface on its
/// fluid side only left the contact line without the interface's pull, and
/// the budget stopped this run at t = 3.3 s.
#[test]
fn surface_tension_alone_keeps_the_energy_of_a_droplet_on_a_wall() {
    let mut simulation = sessile(None, None, 1e-2);
    let area = Observables::measure(&simulation).area;
    let o = run_to(&mut simulation, 3.5);
    println!(
        "square, surface tension alone, t = 3.5 s: wetted {:.4} m, height {:.4} m, area {:+.2} %",
        o.wetted_length,
        o.height,
        100.0 * (o.area / area - 1.0)
    );
    assert!((o.area / area - 1.0).abs() < 0.01);
}

/// Wall adhesion: a cap at the model's angle stays at rest (60°, 120°); the
/// square's way to each angle's cap is `the_square_settles_on_the_cap_of_each_angle`.
#[test]
fn caps_at_the_contact_angle_stay_at_rest() {
    for degrees in [60.0, 120.0] {
        let mut simulation = sessile(Some(degrees), Some(degrees), 0.1);
        let o = run_to(&mut simulation, 1.0);
        println!(
            "cap of {degrees}° at rest, t = 1 s: angles {:.2}° / {:.2}°, max speed {:.2e} m/s",
            o.contact_angle[0], o.contact_angle[1], o.max_speed
        );
        assert!(o.max_speed < 2e-3, "{}", o.max_speed);
        for angle in o.contact_angle {
            assert!((angle - degrees).abs() < 1.0, "{:?}", o.contact_angle);
        }
    }
}

/// The contact line draws back. A cap seeded at 40° retracts to the 60° cap:
/// before points next to a wall could shift along its normal, the light fluid
/// jetted into the gap the receding wedge left at the wall and the energy
/// budget stopped this run at t = 1.2 s. The square dewets completely at
/// 180°: the curvature fit's continuation may turn past the fold limit there
/// (`contact_angle::mirror_angle`). Held at the fold limit, the droplet kept
/// a base of 15–17 mm at 166° (with μ₁ raised, at rest); before the
/// continuation was kept within reach of θ_curr at all, the mirror image at
/// θ_d = 180° against the square's 90° was a cusp back along the interface,
/// nothing pulled, and the angles stayed at 93–106° until the budget stopped
/// the run at 3 s. μ₁ is raised so that the light fluid's stirring does not
/// carry off (or back) a droplet that nothing holds to the floor.
#[test]
fn lines_draw_back_to_a_smaller_and_to_the_non_wetting_angle() {
    let mut simulation = sessile(Some(40.0), Some(60.0), 0.2);
    let o = run_to(&mut simulation, 6.0);
    let (height, length) = cap_shape(60.0, o.area);
    println!(
        "cap of 40° drawn to 60°, t = 6 s: height {:+.2} %, wetted {:+.2} %, angles {:.2}° / {:.2}°",
        100.0 * (o.height / height - 1.0),
        100.0 * (o.wetted_length / length - 1.0),
        o.contact_angle[0],
        o.contact_angle[1]
    );
    assert!((o.height / height - 1.0).abs() < 0.04);
    assert!((o.wetted_length / length - 1.0).abs() < 0.04);
    for angle in o.contact_angle {
        assert!((angle - 60.0).abs() < 4.0, "{:?}", o.contact_angle);
    }

    let mut scene = sessile_scene(None, Some(180.0), 0.5);
    scene.numerics.viscosity = Some(mpldd::physics::settings::ViscosityScheme::Implicit);
    scene.fluid1.viscosity = 0.01;
    let mut simulation = scene.build();
    // The 180° cap's height: the circle's diameter.
    let (diameter, _) = cap_shape(180.0, seeded_area(&simulation));
    let o = run_to(&mut simulation, 8.0);
    println!(
        "square at 180°, t = 8 s: wetted {:.4} m, angles {:.2}° / {:.2}°, height {:+.2} % of the diameter, \
         lowest point {:.2} mm over the floor, kinetic energy {:.1e} J/m",
        o.wetted_length,
        o.contact_angle[0],
        o.contact_angle[1],
        100.0 * (o.height / diameter - 1.0),
        1e3 * (o.centroid[1] - 0.5 * diameter),
        o.kinetic_energy
    );
    assert!(o.wetted_length < 0.004, "{}", o.wetted_length);
    for angle in o.contact_angle {
        assert!(angle > 177.0, "{:?}", o.contact_angle);
    }
    assert!((o.height / diameter - 1.0).abs() < 0.03, "{}", o.height);
    // Still on (or a spacing or two over) the floor.
    assert!(o.centroid[1] - 0.5 * diameter < 0.008, "{:?}", o.centroid);
}

/// The angle sweep of cases.md case 3 at δr 0.004: the square (225 points,
/// 0.0036 m²) settles on the circular cap of its area at every angle from 30°
/// to 150° (180°: `lines_draw_back_to_a_smaller_and_to_the_non_wetting_angle`).
/// μ₂ is raised to 0.2 Pa·s (implicit) so that it comes to rest within 20 s;
/// the equilibrium does not depend on μ₂ (with the case's 0.01 Pa·s the
/// oscillation lasts minutes). Measured: height within 1.1 %, wetted length
/// within 0.5 % but at 150° (−3.8 %: a third of a spacing on its 8.6 δr chord),
/// angles within 1.1°.
#[test]
fn the_square_settles_on_the_cap_of_each_angle() {
    for degrees in [30.0, 60.0, 90.0, 120.0, 150.0] {
        let mut simulation = sessile(None, Some(degrees), 0.2);
        simulation.set_viscosity_scheme(mpldd::physics::settings::ViscosityScheme::Implicit);
        let area = seeded_area(&simulation);
        let o = run_to(&mut simulation, 20.0);
        let (height, length) = cap_shape(degrees, area);
        println!(
            "square at {degrees}°, t = 20 s: height {:+.2} %, wetted {:+.2} %, angles {:.2}° / {:.2}°, kinetic energy {:.1e} J/m",
            100.0 * (o.height / height - 1.0),
            100.0 * (o.wetted_length / length - 1.0),
            o.contact_angle[0],
            o.contact_angle[1],
            o.kinetic_energy
        );
        assert!(
            (o.height / height - 1.0).abs() < 0.03,
            "height {}",
            o.height
        );
        let length_tolerance = if degrees > 140.0 { 0.06 } else { 0.03 };
        assert!(
            (o.wetted_length / length - 1.0).abs() < length_tolerance,
            "wetted {}",
            o.wetted_length
        );
        for angle in o.contact_angle {
            assert!((angle - degrees).abs() < 2.5, "{:?}", o.contact_angle);
        }
    }
}
