//! The reports over the catalogue: their JSON is the command line's
//! contract, so its shape is tested here, where it is built, and the
//! numbers against invariants that would fail if a report carried the
//! wrong field.

use railmodal_catalogue::{MODELS, model, scenario};
use railmodal_duhamel::Instant;
use railmodal_report::{
    CheckReport, Clock, CompareReport, CompareRequest, ConvergeReport, ConvergeRequest, Field, FitReport,
    FitRequest, FrequencyGrid, FrfReport, FrfSource, MatricesReport, MeasuredRecord, ModesReport,
    PolynomialReport, ReportError, RespondReport, RespondRequest, StaticReport, Stepper, SweepReport,
    SweepRequest, SymbolicMatricesReport, SymbolicPolynomialReport, SymbolicRequest, VerifyReport,
    VerifyRequest,
};
use railmodal_response::ContactMode;
use serde_json::Value;

/// Every object's keys in byte order, at every depth: serde_json (without
/// `preserve_order`) always wrote them so, and the typed reports keep that
/// order by declaring their fields alphabetically. A field declared out
/// of order fails here.
fn assert_sorted(value: &Value, path: &str) {
    match value {
        Value::Object(map) => {
            let keys: Vec<&String> = map.keys().collect();
            let mut sorted = keys.clone();
            sorted.sort();
            assert_eq!(keys, sorted, "keys of {path} out of order");
            for (key, value) in map {
                assert_sorted(value, &format!("{path}.{key}"));
            }
        }
        Value::Array(items) => {
            for (index, item) in items.iter().enumerate() {
                assert_sorted(item, &format!("{path}[{index}]"));
            }
        }
        _ => {}
    }
}

/// The report as JSON, with serde_json's default (sorting) map: parsing
/// the serialised text into a `Value` would sort the keys and hide the
/// order, so the text's own key order is read instead.
fn json(report: &impl serde::Serialize) -> Value {
    let text = serde_json::to_string(report).expect("serialises");
    let mut reader = serde_json::Deserializer::from_str(&text);
    let value: Value = serde::Deserialize::deserialize(&mut reader).expect("parses");
    assert_eq!(
        serde_json::to_string(&value).expect("serialises"),
        text,
        "the report's own key order is not the sorted order serde_json writes"
    );
    value
}

/// A short fit of the quarter car's `k` on the record's own clock.
fn fit_of_k(run: CompareRequest) -> FitRequest {
    FitRequest {
        parameters: vec!["k".to_owned()],
        bounds: vec![None],
        run,
        max_iterations: 3,
        clock: Clock::AsRecorded,
    }
}

#[test]
fn every_report_writes_its_keys_in_the_order_the_contract_always_had() {
    for stem in MODELS {
        let model = model(stem);
        assert_sorted(&json(&CheckReport::new(&model, None).expect("check")), stem);
        assert_sorted(&json(&StaticReport::new(&model).expect("static")), stem);
        assert_sorted(&json(&ModesReport::new(&model).expect("modes")), stem);
        assert_sorted(&json(&MatricesReport::new(&model)), stem);
        assert_sorted(&json(&PolynomialReport::new(&model, true).expect("polynomial")), stem);
    }
    let wagon = model("wagon-damped");
    let wedges = scenario("wedges-III", &wagon);
    assert_sorted(&json(&CheckReport::new(&wagon, Some(&wedges)).expect("check")), "check");
    let request = RespondRequest {
        outputs: vec!["body.bounce".to_owned(), "force".to_owned()],
        contact: ContactMode::Linear,
        at: Some(vec![Instant::at(1.0)]),
        extremes: true,
        absolute: false,
        wheel_contact: true,
        plot: None,
    };
    assert_sorted(&json(&RespondReport::new(&wagon, &wedges, &request).expect("respond")), "respond");
    let grid = FrequencyGrid { from: 0.0, to: 10.0, points: 5, log: false };
    let frf =
        FrfReport::new(&wagon, "wagon", FrfSource::Link("primary-11L".to_owned()), "body.bounce", &grid);
    assert_sorted(&json(&frf.expect("frf")), "frf");
    // The frequencies a caller lists are judged by the report itself.
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let refused = FrfReport::at(
            &wagon,
            "wagon",
            FrfSource::Link("primary-11L".to_owned()),
            "body.bounce",
            vec![1.0, bad],
        );
        assert!(
            matches!(&refused, Err(railmodal_report::ReportError::Request { .. })),
            "{bad}: {:?}",
            refused.map(|_| ())
        );
    }
    let sweep = SweepRequest { parameter: "k_s", from: 1e5, to: 1e6, steps: 3, shard: (1, 1) };
    assert_sorted(&json(&SweepReport::new(&wagon, "wagon", &sweep, |_| {}).expect("sweep")), "sweep");
    let symbolic =
        SymbolicRequest { symbols: None, normalised: true, budget: railmodal_assembly::TERM_BUDGET };
    let quarter = model("quarter");
    assert_sorted(
        &json(&SymbolicMatricesReport::new(&quarter, "q", &symbolic).expect("matrices")),
        "symbolic",
    );
    assert_sorted(&json(&SymbolicPolynomialReport::new(&quarter, "q", &symbolic).expect("poly")), "symbolic");
    let plate = scenario("plate-wedge", &quarter);
    let verify = VerifyRequest {
        method: Stepper::Rk45,
        contact: ContactMode::OneSided,
        tolerance: 1e-6,
        rk45_tolerance: 1e-10,
        step: None,
    };
    assert_sorted(&json(&VerifyReport::new(&quarter, &plate, &verify).expect("verify")), "verify");
    let record = MeasuredRecord::from_csv(
        "m.csv",
        "t,plate.bounce,k1:deflection\n0.5,0.001,-0.002\n1.0,0.003,0.001\n",
    )
    .expect("a record");
    let run = CompareRequest { contact: ContactMode::Linear, absolute: false };
    assert_sorted(&json(&CompareReport::new(&quarter, &plate, &record, &run).expect("compare")), "compare");
    assert_sorted(&json(&FitReport::new(&quarter, &plate, &record, &fit_of_k(run)).expect("fit")), "fit");
    for method in [Stepper::Rk45, Stepper::Newmark] {
        let converge = ConvergeRequest { method, contact: ContactMode::Linear, levels: 2, start: None };
        assert_sorted(
            &json(&ConvergeReport::new(&quarter, &plate, &converge).expect("converge")),
            "converge",
        );
    }
}

/// The modes report's frequencies are the eigen solver's, its shapes
/// mass-normalised (φᵀMφ = 1 to rounding) and its energy shares a
/// partition of one, for every catalogue model.
#[test]
fn the_modes_report_carries_mass_normalised_shapes_and_shares_that_sum_to_one() {
    for stem in MODELS {
        let model = model(stem);
        let report = ModesReport::new(&model).expect("modes");
        let system = railmodal_assembly::System::new(&model);
        let n = system.len();
        for mode in &report.modes {
            let phi = &mode.shape;
            let norm: f64 = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| phi[i] * system.mass[(i, j)] * phi[j])
                .sum();
            // A few ulps per term of an n² sum.
            assert!((norm - 1.0).abs() < 1e-12 * n as f64, "{stem} mode {}: φᵀMφ = {norm}", mode.mode);
            let total: f64 = mode.dof_shares.iter().sum();
            assert!((total - 1.0).abs() < 1e-12, "{stem} mode {}: shares sum to {total}", mode.mode);
            assert!(
                (mode.frequency_hz * std::f64::consts::TAU - mode.omega_rad_s).abs()
                    <= 1e-12 * mode.omega_rad_s
            );
        }
        // Σω² = tr M⁻¹K: the report lists every mode, each once.
        let sum: f64 = report.modes.iter().map(|mode| mode.omega_squared).sum();
        let trace: f64 = railmodal_report::PolynomialReport::new(&model, false)
            .map(|polynomial| polynomial.coefficients[n - 1])
            .expect("polynomial");
        assert!((sum - trace).abs() <= 1e-9 * sum, "{stem}: Σω² = {sum}, tr M⁻¹K = {trace}");
    }
}

/// A respond request naming no channel the model has is refused with the
/// name the front end gave the list, not a panic and not an empty report.
#[test]
fn a_respond_request_for_an_unknown_channel_names_the_list_it_came_from() {
    let wagon = model("wagon");
    let wedges = scenario("wedges-I", &wagon);
    let request = RespondRequest {
        outputs: vec!["body.bounc".to_owned()],
        contact: ContactMode::OneSided,
        at: None,
        extremes: false,
        absolute: false,
        wheel_contact: false,
        plot: None,
    };
    let error = RespondReport::new(&wagon, &wedges, &request).expect_err("refused");
    let ReportError::Request { message, .. } = &error else { panic!("a request error: {error}") };
    assert!(message.names(Field::Outputs), "the field is typed: {message:?}");
    assert!(
        message.render(|field| format!("{}=", field.name())).starts_with("outputs= `body.bounc` is neither")
    );
    assert!(error.to_string().starts_with("outputs `body.bounc` is neither"), "{error}");
}

/// A record column named as a channel group (`force`) or as nothing the
/// model has is refused by both `compare` and `fit`, not expanded.
#[test]
fn a_record_channel_the_model_lacks_is_refused() {
    let quarter = model("quarter");
    let plate = scenario("plate-wedge", &quarter);
    let run = CompareRequest { contact: ContactMode::Linear, absolute: false };
    for column in ["force", "plate.bouncy"] {
        let record =
            MeasuredRecord::from_columns("m", vec![0.5, 1.0], vec![(column.to_owned(), vec![0.0, 0.0])])
                .expect("a record");
        let error = CompareReport::new(&quarter, &plate, &record, &run).expect_err("refused");
        assert!(error.to_string().contains(&format!("`{column}` is not a channel")), "{error}");
        assert!(FitReport::new(&quarter, &plate, &record, &fit_of_k(run)).is_err());
    }
}
