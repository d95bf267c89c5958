//! The track frequency response against the single-link responses it is
//! made of, and the response channels against their definitions.

use faer::c64;
use railmodal_assembly::System;
use railmodal_catalogue as catalogue;
use railmodal_modal::{Track, track_frequency_response, unit_weight, weighted_frequency_response};
use railmodal_model::Rail;
use railmodal_response::{Measure, dynamic_channels};

/// The wagon fixtures, undamped and damped.
fn wagons() -> impl Iterator<Item = &'static str> {
    catalogue::MODELS.iter().copied().filter(|stem| stem.starts_with("wagon"))
}

/// Frequencies (Hz) from the static limit through the body and bogie modes.
const FREQUENCIES: [f64; 6] = [0.0, 0.37, 2.73, 7.5378, 13.6, 29.0];

/// Speeds (m/s): at 40 m/s and 29 Hz the wavelength is 1.4 m, under the
/// wheelbase; at 5 m/s and 0.37 Hz it is 13.5 m, the wagon's length.
const SPEEDS: [f64; 2] = [5.0, 40.0];

#[test]
fn the_track_response_is_the_sum_of_the_delayed_single_link_responses() {
    // H_track(ω) = Σ_r f_r e^{iωx_r/V} H_r(ω): the rail factor f_r (1, −1,
    // 0) and the plan x of each rail link read here from the model itself,
    // each single-link H_r the `--input` special case (a unit weight).
    // Every channel of every wagon, all four track inputs. Relative to
    // Σ|f_r H_r|, the size of the terms: by symmetry the sum itself is
    // zero for some channels (a symmetric wagon's roll on an in-phase
    // track), where a ratio to it would compare rounding with rounding.
    let mut worst = 0.0f64;
    let mut compared = 0;
    for stem in wagons() {
        let model = catalogue::model(stem);
        let system = System::new(&model);
        let omegas: Vec<f64> = FREQUENCIES.iter().map(|f| f * std::f64::consts::TAU).collect();
        let rail_links = model.rail_links();
        for channel in dynamic_channels(&model).iter().filter(|c| c.measure != Measure::Rise) {
            let single: Vec<Vec<c64>> = (0..rail_links.len())
                .map(|r| {
                    let weight = unit_weight(&system, r);
                    weighted_frequency_response(&system, &channel.row, &omegas, |_| weight.clone())
                })
                .collect();
            for track in Track::ALL {
                for speed in SPEEDS {
                    let response =
                        track_frequency_response(&model, &system, track, speed, &channel.row, &omegas);
                    for (w, &omega) in omegas.iter().enumerate() {
                        let (mut sum, mut scale) = (c64::new(0.0, 0.0), 0.0);
                        for (r, &link) in rail_links.iter().enumerate() {
                            let link = &model.links[link];
                            let factor = match (track, link.rail().expect("a rail link")) {
                                (Track::InPhase, _) | (Track::Antiphase | Track::Left, Rail::Left) => 1.0,
                                (Track::Right, Rail::Right) => 1.0,
                                (Track::Antiphase, Rail::Right) => -1.0,
                                (Track::Left, Rail::Right) | (Track::Right, Rail::Left) => 0.0,
                            };
                            let delay = c64::from_polar(1.0, omega * link.at[0].value / speed);
                            let term = single[r][w] * delay * factor;
                            sum += term;
                            scale += term.norm();
                        }
                        let error = (response[w] - sum).norm();
                        assert!(
                            error <= 1e-12 * scale,
                            "{stem}: {} on the {} track at {speed} m/s, {} Hz: {} vs {sum}",
                            channel.name,
                            track.as_str(),
                            FREQUENCIES[w],
                            response[w]
                        );
                        if scale > 0.0 {
                            worst = worst.max(error / scale);
                            compared += 1;
                        }
                    }
                }
            }
        }
    }
    eprintln!("worst relative difference {worst:.2e} over {compared} values");
    assert!(compared > 10_000, "{compared}");
}

#[test]
fn velocity_acceleration_and_force_channels_follow_from_their_definitions() {
    // y' = iω y, y'' = −ω² y for every DOF and sensor; a link's dynamic
    // force is −(k + iωb) times its deflection.
    for stem in ["wagon-D-damped", "spatial", "wagon-C"] {
        let model = catalogue::model(stem);
        let system = System::new(&model);
        let all = dynamic_channels(&model);
        let omegas = [0.0, 3.0, 20.0, 90.0];
        for track in Track::ALL {
            let h = |name: &str| {
                let channel = all.iter().find(|c| c.name == name).unwrap_or_else(|| panic!("{name}"));
                track_frequency_response(&model, &system, track, 12.0, &channel.row, &omegas)
            };
            let mut names: Vec<String> = model.dof_names();
            names.extend(model.sensors.iter().map(|s| s.name.clone()));
            for name in names {
                let (y, v, a) =
                    (h(&name), h(&format!("{name}:velocity")), h(&format!("{name}:acceleration")));
                for (w, &omega) in omegas.iter().enumerate() {
                    let scale = y[w].norm() * (1.0 + omega * omega);
                    assert!((v[w] - c64::new(0.0, omega) * y[w]).norm() <= 1e-12 * scale, "{stem}: {name}");
                    assert!((a[w] + y[w] * (omega * omega)).norm() <= 1e-12 * scale, "{stem}: {name}");
                }
            }
            for link in &model.links {
                let (d, f) = (h(&format!("{}:deflection", link.name)), h(&format!("{}:force", link.name)));
                let (k, b) = (link.stiffness.value, link.damping.value);
                // Against the deflection's peak over the frequencies: at
                // ω = 0 an in-phase lift deflects no link, and both sides
                // are rounding of a cancelled sum.
                let peak = d.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for (w, &omega) in omegas.iter().enumerate() {
                    let impedance = c64::new(k, omega * b);
                    let expected = -impedance * d[w];
                    assert!(
                        (f[w] - expected).norm() <= 1e-12 * impedance.norm() * peak,
                        "{stem}: {} at {omega} rad/s: {} vs {expected}",
                        link.name,
                        f[w]
                    );
                }
            }
        }
    }
}
