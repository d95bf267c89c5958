//! The source's measurement campaign (Klimenda et al. 2022, §3.2–3.3) run on
//! the fixtures: four loads (A–D) over four wedge cases (I–IV), without and
//! with dampers, and the source's qualitative statements set beside what the
//! model gives. `fixtures/campaign/README.md` says what each case is and
//! which choices are ours; [`section`] is the part of `docs/validation.md`
//! the validation test regenerates and checks, so the table cannot go stale.
//! `just campaign` regenerates and prints it.

use std::fmt::Write as _;

use railmodal_catalogue as catalogue;
use railmodal_duhamel::Instant;
use railmodal_report::{RespondReport, RespondRequest, WheelSummary};
use railmodal_response::ContactMode;

/// The wedge cases, by scenario fixture.
const CASES: [&str; 4] = ["I", "II", "III", "IV"];

/// The source's transducers as the channels that read what they read:
/// 1L/1R are frame to wheelset, which is the primary spring's length even
/// while the wheel flies (the sensors `1L`/`1R` measure to the rail).
const ONE_L: &str = "primary-11L:deflection";
const ONE_R: &str = "primary-11R:deflection";

/// What one run gives the table and the statements.
struct Run {
    /// Largest |1L|, |1R|, |2L|, |2R|, m.
    one: [f64; 2],
    two: [f64; 2],
    /// 1L's largest extension and compression from static, m.
    one_left_range: (f64, f64),
    /// Static 2L − 2R from the unloaded geometry, m.
    two_static_difference: f64,
    /// Largest |3L:acceleration|, |3R:acceleration| (m/s²) and when 3L's is.
    three: [f64; 2],
    three_left_time: f64,
    /// When |1R| (the loaded side of load B) is largest, s.
    one_right_time: f64,
    /// Largest |bogie-1.roll| and |bogie-1.pitch|, rad.
    bogie_roll: f64,
    bogie_pitch: f64,
    wheels: Vec<WheelSummary>,
    /// The leading wheels' drop instants (left, right), s.
    drops: [Vec<f64>; 2],
    /// When 1L stays below 5 % of its peak, s after the last wheel has
    /// left the last wedge (negative: before; None: not within the record).
    settles_after: Option<f64>,
    end: f64,
    /// Whether the wheels are wheelsets on contacts (their rail links
    /// `contact-…`).
    wheelsets: bool,
}

/// The four fixtures of each load: without and with dampers, with
/// massless wheels and with wheelsets (`catalogue::WHEELSETS`).
const VARIANTS: [Variant; 4] = [(false, false), (true, false), (false, true), (true, true)];

/// Whether a fixture has dampers, and whether it has wheelsets.
type Variant = (bool, bool);

fn stem(load: &str, (damped, wheelsets): Variant) -> String {
    format!(
        "wagon-{load}{}{}",
        if damped { "-damped" } else { "" },
        if wheelsets { "-wheelsets" } else { "" }
    )
}

/// A wheel's rail link: the primary spring of a massless wheel, the
/// contact of a wheelset's (`primary-11L` → `contact-11L`).
fn rail_link(wheel: &str, wheelsets: bool) -> String {
    match wheel.strip_prefix("primary-") {
        Some(rest) if wheelsets => format!("contact-{rest}"),
        _ => wheel.to_owned(),
    }
}

fn run(load: &str, case: &str, variant: Variant) -> Run {
    run_model(catalogue::model(&stem(load, variant)), case, variant.1)
}

fn run_model(model: railmodal_model::Model, case: &str, wheelsets: bool) -> Run {
    let scenario = catalogue::scenario(&format!("wedges-{case}"), &model);
    let names = [
        ONE_L,
        ONE_R,
        "2L",
        "2R",
        "3L:acceleration",
        "3R:acceleration",
        "bogie-1.roll",
        "bogie-1.pitch",
        "primary-11L:height",
        "primary-11R:height",
        "height",
    ];
    let names: Vec<String> = names
        .iter()
        .map(|name| match name.split_once(':') {
            Some((wheel, "height")) => format!("{}:height", rail_link(wheel, wheelsets)),
            _ => (*name).to_owned(),
        })
        .collect();
    let request = RespondRequest {
        outputs: names.clone(),
        contact: ContactMode::OneSided,
        at: None,
        extremes: false,
        absolute: false,
        wheel_contact: true,
        plot: None,
    };
    let report = RespondReport::new(&model, &scenario, &request).expect("the campaign's runs are valid");
    let response = &report.response;
    let column = |name: &str| response.channel(response.find(name).expect("a requested channel"));
    let peak = |name: &str| column(name).iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let times = &response.times;
    let drops_of = |name: &str| -> Vec<f64> {
        let h = column(name);
        (1..h.len()).filter(|&i| h[i - 1] - h[i] > 0.02).map(|i| times[i]).collect()
    };
    // The last instant any wheel's rail height is not zero: the excitation
    // is over after the next sample.
    let heights: Vec<usize> =
        (0..response.channels.len()).filter(|&c| response.channels[c].name.ends_with(":height")).collect();
    let last_feature = (0..times.len())
        .rev()
        .find(|&i| heights.iter().any(|&c| response.values[(i, c)] != 0.0))
        .map_or(0.0, |i| times[(i + 1).min(times.len() - 1)]);
    let one_left = column(ONE_L);
    let one_peak = peak(ONE_L);
    let last_large =
        (0..times.len()).rev().find(|&i| one_left[i].abs() > 0.05 * one_peak).map_or(0.0, |i| times[i]);
    let end = *times.last().expect("samples");
    let one_right = column(ONE_R);
    let one_right_index = (0..one_right.len())
        .max_by(|&a, &b| one_right[a].abs().total_cmp(&one_right[b].abs()))
        .expect("samples");
    let three_left = column("3L:acceleration");
    let three_left_index = (0..three_left.len())
        .max_by(|&a, &b| three_left[a].abs().total_cmp(&three_left[b].abs()))
        .expect("samples");

    let statics_request = RespondRequest {
        outputs: vec!["2L".to_owned(), "2R".to_owned()],
        at: Some(vec![Instant::at(0.0)]),
        absolute: true,
        wheel_contact: false,
        ..request
    };
    let statics = RespondReport::new(&model, &scenario, &statics_request).expect("static seating");
    Run {
        one: [one_peak, peak(ONE_R)],
        two: [peak("2L"), peak("2R")],
        one_left_range: (
            one_left.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            one_left.iter().copied().fold(f64::INFINITY, f64::min),
        ),
        // A symmetric load's difference is rounding: 0, not a signed zero
        // that differs from machine to machine.
        two_static_difference: Some(statics.response.values[(0, 0)] - statics.response.values[(0, 1)])
            .filter(|d| d.abs() > 1e-9)
            .unwrap_or(0.0),
        three: [three_left[three_left_index].abs(), peak("3R:acceleration")],
        three_left_time: times[three_left_index],
        one_right_time: times[one_right_index],
        bogie_roll: peak("bogie-1.roll"),
        bogie_pitch: peak("bogie-1.pitch"),
        wheels: report.summary.wheels,
        drops: [
            drops_of(&format!("{}:height", rail_link("primary-11L", wheelsets))),
            drops_of(&format!("{}:height", rail_link("primary-11R", wheelsets))),
        ],
        wheelsets,
        settles_after: (last_large < end - 1.0).then_some(last_large - last_feature),
        end,
    }
}

fn mm(value: f64) -> String {
    format!("{:.1}", value * 1e3)
}

impl Run {
    /// The wheel with the smallest total force: its link, Q_min and Q₀, N.
    fn weakest_wheel(&self) -> &WheelSummary {
        self.wheels.iter().min_by(|a, b| a.minimum_force.total_cmp(&b.minimum_force)).expect("wheels")
    }

    /// Flights of the left and the right wheels.
    fn flights(&self) -> [usize; 2] {
        let side = |suffix: char| {
            self.wheels.iter().filter(|w| w.link.ends_with(suffix)).map(|w| w.contact_lost.len()).sum()
        };
        [side('L'), side('R')]
    }

    /// A wheel by its massless name (`primary-11L`: a wheelset's contact).
    fn wheel(&self, link: &str) -> &WheelSummary {
        let link = rail_link(link, self.wheelsets);
        self.wheels.iter().find(|w| w.link == link).expect("a wagon wheel")
    }

    /// Of the leading wheel on `side` (0 left, 1 right): after how many of
    /// its drops off a wedge it is in the air, of how many, and its time in
    /// the air over the record, s.
    fn flights_after_drops(&self, side: usize) -> (usize, usize, f64) {
        let wheel = self.wheel(["primary-11L", "primary-11R"][side]);
        let drops = &self.drops[side];
        // A drop is sampled at the first grid instant after it (1 ms grid):
        // the wheel is in the air after it if a flight starts by then and
        // ends after the drop.
        let in_air = |t: f64| wheel.contact_lost.iter().any(|f| f.start <= t && f.end > t - 1e-3);
        let followed = drops.iter().filter(|&&t| in_air(t)).count();
        (followed, drops.len(), wheel.time_in_air.unwrap_or(0.0))
    }

    fn settles(&self) -> String {
        match self.settles_after {
            None => format!("not within {:.0} s", self.end),
            Some(t) if t > 0.0 => format!("{t:.1} s"),
            Some(_) => "before it".to_owned(),
        }
    }
}

fn table(out: &mut String, (damped, wheelsets): Variant, runs: &[(&str, &str, &Run)]) {
    let heading = match (damped, wheelsets) {
        (false, false) => "Without dampers, as the source's wagon (`wagon-<load>`)",
        (true, false) => {
            "With the dampers of `wagon-damped` (5 kN·s/m per primary spring, 8 kN·s/m per secondary group)"
        }
        (false, true) => "Without dampers, with wheelsets (`wagon-<load>-wheelsets`)",
        (true, true) => "With dampers and wheelsets (`wagon-<load>-damped-wheelsets`)",
    };
    let _ = writeln!(
        out,
        "\n### {heading}\n\n\
         | case | 1L / 1R [mm] | 2L / 2R [mm] | 2L − 2R static [mm] | smallest wheel force [kN] | flights left / right | 3L / 3R [m/s²] | 1L below 5 % |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (load, case, run) in runs {
        let weakest = run.weakest_wheel();
        let [left, right] = run.flights();
        let _ = writeln!(
            out,
            "| {load}-{case} | {} / {} | {} / {} | {:+.1} | {:.1} (`{}`, Q₀ {:.1}) | {left} / {right} | {:.2} / {:.2} | {} |",
            mm(run.one[0]),
            mm(run.one[1]),
            mm(run.two[0]),
            mm(run.two[1]),
            run.two_static_difference * 1e3,
            weakest.minimum_force / 1e3,
            weakest.link,
            weakest.static_force / 1e3,
            run.three[0],
            run.three[1],
            run.settles(),
        );
    }
}

/// How far the chattering runs are determined: A-III, damped, run again
/// with k_s one part in 10¹³ larger, with wheelsets and with massless
/// wheels (`wheelsets` and `massless` are the runs as tabled).
fn sensitivity(out: &mut String, wheelsets: &Run, massless: &Run) {
    let nudged = |stem: &str, wheelsets: bool| {
        let mut model = catalogue::model(stem);
        let k_s = model.parameter("k_s").expect("the wagon has k_s");
        model.set_parameter("k_s", k_s * (1.0 + 1e-13)).expect("k_s is a parameter");
        run_model(model, "III", wheelsets)
    };
    let (with, without) = (nudged("wagon-A-damped-wheelsets", true), nudged("wagon-A-damped", false));
    // The paragraph's claims, held: a chattering run moves, the massless
    // wheels' does not.
    assert_ne!(with.flights(), wheelsets.flights(), "the chattering run did not move: reword the paragraph");
    assert_eq!(without.flights(), massless.flights(), "the massless wheels' run moved: reword the paragraph");
    let [left, right] = wheelsets.flights();
    let [nudged_left, nudged_right] = with.flights();
    let [massless_left, massless_right] = massless.flights();
    let _ = writeln!(
        out,
        "\n### How far the chattering runs are determined\n\n\
         With wheelsets, the wheels chatter on their stiff contacts (hundreds of flights a\n\
         wheel), and such a run depends on the last bits of its arithmetic, as a ball bouncing\n\
         on a shaken table does: the same build with k_s one part in 10¹³ larger flies the\n\
         damped wheelsets of A-III {nudged_left} / {nudged_right} times (left / right) instead of \
         {left} / {right},\n\
         while the massless wheels' A-III keeps its {massless_left} / {massless_right}. The \
         wheelset tables' flights, and\n\
         the peaks and instants reached while chattering, are one of many equally exact\n\
         trajectories: orders of magnitude, not digits another build (or another release of\n\
         railmodal) reproduces."
    );
}

/// One statement of the source beside the model's figures: the case, the
/// source's words, what the undamped and the damped fixtures give, and
/// whether they agree by the stated criterion.
struct Statement {
    case: &'static str,
    source: &'static str,
    criterion: &'static str,
    model: [String; 4],
    agrees: [bool; 4],
}

fn verdict(agrees: bool) -> &'static str {
    if agrees { "agrees" } else { "**differs**" }
}

fn statements<'r>(find: &dyn Fn(&str, &str, Variant) -> &'r Run) -> Vec<Statement> {
    let each = |f: &dyn Fn(Variant) -> (String, bool)| {
        let results = VARIANTS.map(f);
        (results.clone().map(|r| r.0), results.map(|r| r.1))
    };
    let both = |f: &dyn Fn(&Run) -> (String, bool), load: &str, case: &str| each(&|v| f(find(load, case, v)));
    let mut list = Vec::new();
    let mut push = |case, source, criterion, (model, agrees): ([String; 4], [bool; 4])| {
        list.push(Statement { case, source, criterion, model, agrees });
    };
    push(
        "A-I",
        "\"The waveform [1L, frame to wheelset] is symmetric about zero displacement.\"",
        "largest extension and compression of 1L within 25 % of each other",
        both(
            &|r| {
                let (up, down) = r.one_left_range;
                let agrees = (up + down).abs() <= 0.25 * up.max(-down);
                (format!("+{} / {} mm", mm(up), mm(down)), agrees)
            },
            "A",
            "I",
        ),
    );
    push(
        "A-I",
        "\"The chassis frame is rotated relative to the longitudinal and transverse axes when crossing the wedges.\"",
        "the leading bogie both rolls and pitches (above 10⁻⁶ rad)",
        both(
            &|r| {
                // Below 10⁻¹² rad a rotation is rounding, whose last digits
                // differ from machine to machine.
                let angle = |a: f64| if a < 1e-12 { "< 1e-12".to_owned() } else { format!("{a:.1e}") };
                (
                    format!("roll {} rad, pitch {} rad", angle(r.bogie_roll), angle(r.bogie_pitch)),
                    r.bogie_roll > 1e-6 && r.bogie_pitch > 1e-6,
                )
            },
            "A",
            "I",
        ),
    );
    push(
        "A-IV",
        "\"At certain stages the chassis wheel loses contact with the rail.\"",
        "the leading wheels fly",
        both(
            &|r| {
                let flights =
                    r.wheel("primary-11L").contact_lost.len() + r.wheel("primary-11R").contact_lost.len();
                (format!("{flights} flights of 11L and 11R"), flights > 0)
            },
            "A",
            "IV",
        ),
    );
    push(
        "D-I",
        "\"The maximum displacement [1L/1R] is less than that of variant A-IV.\"",
        "largest |1L|, |1R| of D-I below A-IV's",
        each(&|variant| {
            let (d, a) = (find("D", "I", variant), find("A", "IV", variant));
            let (d, a) = (d.one[0].max(d.one[1]), a.one[0].max(a.one[1]));
            (format!("{} against {} mm", mm(d), mm(a)), d < a)
        }),
    );
    push(
        "D-I",
        "\"The [body to frame, 2L/2R] displacements are much larger at their maximum values than between the chassis frame and the wheelset … reach a maximum of about 18 mm.\"",
        "largest |2L|, |2R| at least 1.5 × the largest |1L|, |1R|, and 18 mm within 30 %",
        both(
            &|r| {
                let (two, one) = (r.two[0].max(r.two[1]), r.one[0].max(r.one[1]));
                (
                    format!("{} against {} mm", mm(two), mm(one)),
                    two >= 1.5 * one && (two * 1e3 - 18.0).abs() <= 0.3 * 18.0,
                )
            },
            "D",
            "I",
        ),
    );
    push(
        "D-IV",
        "\"Displacement … between the chassis frame and the wheelset reaches more than 20 mm at the maximum (this is less than the wedge height).\"",
        "largest |1L|, |1R| between 20 mm and the wedges' 30 mm",
        both(
            &|r| {
                let one = r.one[0].max(r.one[1]);
                (format!("{} mm", mm(one)), one > 0.020 && one < 0.030)
            },
            "D",
            "IV",
        ),
    );
    push(
        "D-IV",
        "\"The decay to an acceptable value occurs relatively quickly, in about 20 s.\"",
        "1L below 5 % of its peak from 10–30 s after the last wedge",
        both(&|r| (r.settles(), r.settles_after.is_some_and(|t| (10.0..=30.0).contains(&t))), "D", "IV"),
    );
    push(
        "B-III",
        "\"The larger amplitude after dropping from the wedges are on the unloaded side.\" (B is loaded on the right)",
        "largest |1L| above the largest |1R|",
        both(
            &|r| (format!("1L {} mm, 1R {} mm", mm(r.one[0]), mm(r.one[1])), r.one[0] > r.one[1]),
            "B",
            "III",
        ),
    );
    push(
        "B-III",
        "\"After the last wedge jump on the loaded side the displacement is maximum.\"",
        "|1R| largest after the leading right wheel's last drop off a wedge",
        both(
            &|r| {
                let last = r.drops[1].last().copied().unwrap_or(f64::INFINITY);
                (format!("at {:.2} s (last drop {last:.2} s)", r.one_right_time), r.one_right_time >= last)
            },
            "B",
            "III",
        ),
    );
    push(
        "B-III",
        "\"On the unloaded side, there is a significant loss of wheel–rail contact after each wedge, while on the loaded side there are only two significant peaks, after the first and last wedges.\"",
        "the leading left wheel flies after every drop and the right one after only two of its three",
        both(
            &|r| {
                let (left, left_drops, left_air) = r.flights_after_drops(0);
                let (right, right_drops, right_air) = r.flights_after_drops(1);
                (
                    format!(
                        "11L after {left} of {left_drops} drops ({:.0} ms in the air), 11R after {right} of {right_drops} ({:.0} ms)",
                        left_air * 1e3,
                        right_air * 1e3
                    ),
                    left == left_drops && right == 2 && right_drops == 3,
                )
            },
            "B",
            "III",
        ),
    );
    push(
        "B-III",
        "\"The relative displacement between the car body and the chassis frame [2L, 2R] are relatively far apart (about 35 mm) … the left side was already lightened before the test.\"",
        "static 2L − 2R within 30 % of 35 mm, 2L the longer",
        both(
            &|r| {
                let d = r.two_static_difference * 1e3;
                (format!("{d:+.1} mm"), d > 0.0 && (d - 35.0).abs() <= 0.3 * 35.0)
            },
            "B",
            "III",
        ),
    );
    push(
        "B-III",
        "\"The maximum deflections of the loaded side are higher than those of the unloaded side when jumping off the wedges.\"",
        "largest |2R| above the largest |2L|",
        both(
            &|r| (format!("2L {} mm, 2R {} mm", mm(r.two[0]), mm(r.two[1])), r.two[1] > r.two[0]),
            "B",
            "III",
        ),
    );
    push(
        "B-III",
        "\"The vertical acceleration in the middle of the car body … was higher on the unloaded side (3L) than on the loaded side (3R).\"",
        "largest |3L:acceleration| above the largest |3R:acceleration|",
        both(
            &|r| (format!("3L {:.2}, 3R {:.2} m/s²", r.three[0], r.three[1]), r.three[0] > r.three[1]),
            "B",
            "III",
        ),
    );
    push(
        "B-III",
        "\"The maximum value was reached after crossing the first wedge, and the maxima decreased when crossing the other wedges.\"",
        "3L's largest acceleration before the leading left wheel drops off its second wedge",
        both(
            &|r| {
                let second = r.drops[0].get(1).copied().unwrap_or(f64::INFINITY);
                (
                    format!("at {:.2} s (second drop {second:.2} s)", r.three_left_time),
                    r.three_left_time < second,
                )
            },
            "B",
            "III",
        ),
    );
    list
}

/// The campaign's part of `docs/validation.md`.
pub(crate) fn section() -> String {
    let mut runs: Vec<(&str, &str, Variant, Run)> = Vec::new();
    let mut work: Vec<(&str, &str, Variant)> = Vec::new();
    for variant in VARIANTS {
        for load in catalogue::WAGON_LOADS {
            for case in CASES {
                work.push((load, case, variant));
            }
        }
    }
    // 64 independent runs (the chattering wheelsets' take seconds each in a
    // debug build): on every core, each thread taking the next in turn.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(1, usize::from).min(work.len());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&(load, case, variant)) = work.get(index) else { break };
                    let result = run(load, case, variant);
                    done.lock().expect("no thread panicked").push((index, result));
                }
            });
        }
    });
    let mut done = done.into_inner().expect("no thread panicked");
    done.sort_by_key(|(index, _)| *index);
    for ((load, case, variant), (_, result)) in work.into_iter().zip(done) {
        runs.push((load, case, variant, result));
    }
    let find = |load: &str, case: &str, variant: Variant| -> &Run {
        &runs
            .iter()
            .find(|(l, c, v, _)| *l == load && *c == case && *v == variant)
            .expect("every case runs")
            .3
    };
    let mut out = String::from(
        "\n## The source's campaign\n\n\
         Four loads of the source's wagon (A–D) over four wedge cases (I–IV), as\n\
         `fixtures/campaign/README.md` defines them from the source's text (what the text\n\
         leaves open — wedge height and length, positions, speed — is chosen and marked so\n\
         there), with one-sided contact. The source measured 30 combinations (its Figure 8)\n\
         and discusses A-I, A-IV, D-I, D-IV and B-III; its text never names load C or case II,\n\
         which complete railmodal's grid. 1L/1R are the leading wheelset's primary springs\n\
         (frame to wheelset, the spring's length while the wheel flies), 2L/2R and 3L/3R the\n\
         fixtures' sensors; displacements are from static equilibrium, their largest\n\
         magnitude over the 30 s record; \"2L − 2R static\" is the seating the source's traces\n\
         include (`respond --absolute` at t = 0). Flights are lift-off to touchdown, every\n\
         wheel; \"1L below 5 %\" is how long after the last wheel leaves the last wedge 1L stays\n\
         below 5 % of its peak. `just campaign` prints these tables.\n",
    );
    for variant in VARIANTS {
        let selected: Vec<(&str, &str, &Run)> =
            runs.iter().filter(|(_, _, v, _)| *v == variant).map(|(l, c, _, r)| (*l, *c, r)).collect();
        table(&mut out, variant, &selected);
    }
    sensitivity(&mut out, find("A", "III", (true, true)), find("A", "III", (true, false)));
    out.push_str(
        "\n### The source's statements beside the model\n\n\
         The source reports its measurements in words and figures without numbers for most\n\
         of them; each statement below is judged by the criterion in its row, on the\n\
         undamped wagon (the source's, \"without damping (shock absorbers)\") and on the\n\
         damped variant, each with massless wheels and with wheelsets. Where they differ the\n\
         model is not tuned to agree: its masses, stiffnesses and the wedges' height are\n\
         chosen. With massless wheels the primary springs stand on the rails, and under\n\
         one-sided contact a wheel leaves its rail where its spring would pull it down; with\n\
         wheelsets (1.4 t each, on Hertzian contacts of 9.94·10⁸ N/m, `fixtures/README.md`)\n\
         the wheelset falls after a drop under gravity and its springs, flies and lands\n\
         through the stiff contact, and 1L/1R are the frame against the wheelset. Zeros: 1L/1R, 2L/2R and the\n\
         wheel forces are judged from static equilibrium, except where a row says static (the\n\
         seating from the unloaded geometry). The B-III seating's agreement with the source's\n\
         \"about 35 mm\" is set by two chosen numbers, the load's lateral offset and the\n\
         secondary stiffness k_s: it shows the model can seat so, not that it predicts it.\n\n\
         | case | the source | criterion | undamped | verdict | damped | verdict | undamped, wheelsets | verdict | damped, wheelsets | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let statements = statements(&find);
    for statement in &statements {
        let _ = write!(out, "| {} | {} | {} |", statement.case, statement.source, statement.criterion);
        for (model, agrees) in statement.model.iter().zip(statement.agrees) {
            let _ = write!(out, " {model} | {} |", verdict(agrees));
        }
        out.push('\n');
    }
    let agreeing = |i: usize| statements.iter().filter(|s| s.agrees[i]).count();
    let _ = writeln!(
        out,
        "\nOf {} statements, {} agree with the undamped wagon and {} with the damped one; with \
         wheelsets, {} and {}.",
        statements.len(),
        agreeing(0),
        agreeing(1),
        agreeing(2),
        agreeing(3)
    );
    // Plainly, each statement whose verdict the wheelsets turn round.
    let turned = |undamped: bool| -> Vec<String> {
        let (massless, wheelsets) = if undamped { (0, 2) } else { (1, 3) };
        statements
            .iter()
            .filter(|s| s.agrees[massless] != s.agrees[wheelsets])
            .map(|s| {
                let now = if s.agrees[wheelsets] { "agrees" } else { "differs" };
                format!("{} ({}): {now} with wheelsets", s.case, s.criterion)
            })
            .collect()
    };
    for (undamped, words) in [(true, "Undamped"), (false, "Damped")] {
        let list = turned(undamped);
        let _ = writeln!(
            out,
            "\n{words}, the wheelsets turn {} verdict{} round{}{}",
            list.len(),
            if list.len() == 1 { "" } else { "s" },
            if list.is_empty() { "." } else { ": " },
            list.join("; ")
        );
    }
    out.push_str(
        "\nWhat the unsprung mass changes. A massless wheel under an undamped spring follows\n\
         a drop at once, its spring's extension clipped at N₀/k (the 1L extension of A-I,\n\
         +29.2 mm), and under a damped one it leaves with rise = the drop and floats down;\n\
         a wheelset instead falls ballistically and lands with an impact through the\n\
         contact, so the clipping is gone (A-I's extension grows beyond N₀/k) and the\n\
         flights are many short bounces, counted one by one in the tables. The contacts\n\
         have no damping of their own: without the suspension's dampers nothing dissipates\n\
         the wheelsets' bouncing, which then pumps the whole wagon for the rest of the\n\
         record (1L and 2L of 40–140 mm, 1L never below 5 % within 30 s) — an idealisation\n\
         of the undamped model, which a real contact's small damping would end. With the\n\
         dampers the wheelset wagon behaves much as the massless one does (1L of 14–26 mm,\n\
         settling within 2 s), its wheels bouncing a few hundred times at each drop instead\n\
         of floating down.\n",
    );
    out
}
