//! LegParams and Model through serde: the schema every front end reads.
#![cfg(feature = "serde")]

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{LegParams, Model};

#[test]
fn a_leg_survives_a_json_round_trip_with_an_unlimited_torque() {
    let mut params = LegParams::<f64>::paper_default();
    params.m2 = 0.95;
    params.torque_limit.y = 4.0;
    let text = serde_json::to_string(&params).unwrap();
    // JSON has no infinity: the unlimited joints are written as null and read back as +inf.
    assert!(text.contains("\"torque_limit\":[null,4.0,null]"), "{text}");
    let back: LegParams<f64> = serde_json::from_str(&text).unwrap();
    assert_eq!(back, params);
}

#[test]
fn missing_fields_take_the_papers_values() {
    let params: LegParams<f64> =
        serde_json::from_str(r#"{"a2": 0.2, "gravity": [0, 1, 9]}"#).unwrap();
    let paper = LegParams::<f64>::paper_default();
    assert_eq!(params.a2, 0.2);
    assert_eq!(params.gravity, Vector3::new(0.0, 1.0, 9.0));
    assert_eq!(params.a3, paper.a3);
    assert_eq!(params.inertia2, paper.inertia2);
    let empty: LegParams<f32> = serde_json::from_str("{}").unwrap();
    assert_eq!(empty, LegParams::<f32>::paper_default());
}

#[test]
fn unknown_fields_and_wrong_lengths_are_errors_that_name_them() {
    let e = serde_json::from_str::<LegParams<f64>>(r#"{"mass2": 1.0}"#).unwrap_err();
    assert!(e.to_string().contains("mass2"), "{e}");
    // Too short, too long, and a number where the vector goes: each says what was expected.
    for bad in [
        r#"{"gravity": [0, 9.81]}"#,
        r#"{"gravity": [0, 0, 9.81, 1]}"#,
        r#"{"gravity": 9.81}"#,
        r#"{"viscous": [0.1, 0.1]}"#,
        r#"{"viscous": 0.1}"#,
    ] {
        let e = serde_json::from_str::<LegParams<f64>>(bad).unwrap_err();
        assert!(
            e.to_string().contains("an array of 3 numbers"),
            "{bad}: {e}"
        );
    }
    assert!(serde_json::from_str::<LegParams<f64>>(r#"{"m2": "heavy"}"#).is_err());
}

#[test]
fn models_read_and_write_their_names() {
    for model in Model::ALL {
        let text = serde_json::to_string(&model).unwrap();
        assert_eq!(text, format!("\"{model}\""));
        assert_eq!(serde_json::from_str::<Model>(&text).unwrap(), model);
        assert_eq!(model.to_string().parse::<Model>(), Ok(model));
    }
    assert!("Full".parse::<Model>().is_err());
    assert!(serde_json::from_str::<Model>("\"complete\"").is_err());
    // The error says what a model may be called.
    let message = "Full".parse::<Model>().unwrap_err().to_string();
    for model in Model::ALL {
        assert!(message.contains(&format!("\"{model}\"")), "{message}");
    }
}
