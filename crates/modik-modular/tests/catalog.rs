//! Catalogs: the built-in pools, file round trips, and one test per
//! validation error.
#![allow(clippy::unwrap_used, missing_docs)]

use modik_modular::{Catalog, Error, Format, ModuleDescription, ModuleKind};

fn toml_error(text: &str) -> Error {
    Catalog::from_toml_str(text).unwrap_err()
}

const ONE_MODULE: &str = r#"
name = "one"

[[modules]]
label = "1"
kind = "prismatic"
axes = [[1.0, 0.0, 0.0]]
ranges = [[0.0, 1.0]]
mass_kg = 2.0
"#;

#[test]
fn the_simple_robot_is_three_prismatic_modules_and_the_rotary_joint() {
    let catalog = Catalog::simple_robot();
    let kinds: Vec<ModuleKind> = catalog.modules().iter().map(|m| m.kind()).collect();
    assert_eq!(
        kinds,
        [
            ModuleKind::Prismatic,
            ModuleKind::Prismatic,
            ModuleKind::Prismatic,
            ModuleKind::RotaryZx
        ]
    );
    let labels: Vec<&str> = catalog.modules().iter().map(|m| m.label()).collect();
    assert_eq!(labels, ["1", "2", "3", "4"]);
    for module in catalog.modules() {
        assert_eq!(module.mass_kg(), 0.0);
        assert_eq!(module.end_effector_m().norm(), 0.0);
        assert!(module.joints().iter().all(|j| j.range.is_none()));
    }
    assert_eq!(catalog.modules()[3].dof(), 2);
}

#[test]
fn the_three_stage_robot_has_table_1s_parts_and_slots() {
    let catalog = Catalog::three_stage_robot();
    let masses: Vec<f64> = catalog.modules().iter().map(|m| m.mass_kg()).collect();
    assert_eq!(masses, [44.1, 4.6, 2.0]);
    let dofs: Vec<usize> = catalog.modules().iter().map(|m| m.dof()).collect();
    assert_eq!(dofs, [1, 2, 1]);
    assert_eq!(catalog.slot(0).translation.vector.z, 1.950);
    assert_eq!(catalog.slot(1).translation.vector.y, 0.15);
    assert_eq!(catalog.slot(2).translation.vector.y, 0.15);
    assert_eq!(catalog.slot(3), modik_geometry::Pose::identity());
    let part2 = &catalog.modules()[1];
    let upper: Vec<f64> = part2
        .joints()
        .iter()
        .map(|j| j.range.unwrap().upper)
        .collect();
    assert_eq!(upper, [0.15, 0.15]);
    // Inertias are symmetric positive definite (validation checked them).
    for module in catalog.modules() {
        assert!(module.inertia_kg_m2().symmetric_eigenvalues().min() > 0.0);
    }
}

#[test]
fn built_in_catalogs_round_trip_through_toml_and_json() {
    for catalog in [Catalog::simple_robot(), Catalog::three_stage_robot()] {
        let toml_text = catalog.to_toml_string();
        assert_eq!(Catalog::from_toml_str(&toml_text).unwrap(), catalog);
        let json_text = serde_json::to_string(&catalog).unwrap();
        assert_eq!(Catalog::from_json_str(&json_text).unwrap(), catalog);
    }
}

#[test]
fn a_module_description_converts_alone() {
    let description = ModuleDescription {
        label: "7".into(),
        kind: "revolute".into(),
        axes: Some(vec![[0.0, 0.0, 2.0]]),
        ranges: None,
        mass_kg: 1.0,
        inertia_kg_m2: [[0.0; 3]; 3],
        centre_of_mass_m: [0.0; 3],
        end_effector_m: [0.1, 0.0, 0.0],
    };
    let module = modik_modular::Module::try_from(description).unwrap();
    assert_eq!(module.joints()[0].axis.z, 1.0);
}

#[test]
fn malformed_toml_gives_its_line() {
    let err = toml_error("name = \"x\"\n[[modules]\nlabel = 1\n");
    match &err {
        Error::Parse {
            format: Format::Toml,
            line: Some(2),
            ..
        } => {}
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("line 2"), "{err}");
}

#[test]
fn a_missing_field_is_named_by_the_parser() {
    let err = toml_error("[[modules]]\nkind = \"prismatic\"\n");
    assert!(matches!(err, Error::Parse { .. }));
    assert!(err.to_string().contains("label"), "{err}");
}

#[test]
fn an_unknown_field_is_named_by_the_parser() {
    let err = toml_error(&format!("{ONE_MODULE}colour = \"red\"\n"));
    assert!(matches!(err, Error::Parse { line: Some(_), .. }), "{err:?}");
    assert!(err.to_string().contains("colour"), "{err}");
}

#[test]
fn malformed_json_gives_its_line_and_column() {
    let err = Catalog::from_json_str("{\n  \"modules\": [\n    {\"label\": \"1\",,}\n  ]\n}")
        .unwrap_err();
    match &err {
        Error::Parse {
            format: Format::Json,
            line: Some(3),
            column: Some(_),
            message,
        } => assert!(!message.contains("at line"), "{message}"),
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("line 3"), "{err}");
}

#[test]
fn an_unknown_kind_names_the_field_and_line() {
    let text = ONE_MODULE.replace("\"prismatic\"", "\"telescopic\"");
    let err = toml_error(&text);
    match &err {
        Error::UnknownKind { at, kind } => {
            assert_eq!(kind, "telescopic");
            assert_eq!((at.table, at.index, at.field), ("modules", 0, "kind"));
            assert_eq!(at.line, Some(6));
        }
        other => panic!("unexpected {other:?}"),
    }
    let message = err.to_string();
    assert!(
        message.contains("telescopic") && message.contains("`kind`") && message.contains("line 6"),
        "{message}"
    );
}

#[test]
fn a_duplicate_label_names_both_entries() {
    let text = format!(
        "{ONE_MODULE}{}",
        &ONE_MODULE[ONE_MODULE.find("[[modules]]").unwrap()..]
    );
    let err = toml_error(&text);
    match &err {
        Error::DuplicateLabel {
            at,
            label,
            first_index: 0,
        } => {
            assert_eq!(label, "1");
            assert_eq!((at.index, at.field, at.line), (1, "label", Some(11)));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("modules[0]"), "{err}");
}

#[test]
fn an_empty_range_is_rejected() {
    let err = toml_error(&ONE_MODULE.replace("[[0.0, 1.0]]", "[[0.5, 0.5]]"));
    match &err {
        Error::InvalidRange {
            at,
            dof: 0,
            lower,
            upper,
        } => {
            assert_eq!((*lower, *upper), (0.5, 0.5));
            assert_eq!((at.field, at.line), ("ranges", Some(8)));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("[0.5, 0.5]"), "{err}");
}

#[test]
fn an_inverted_range_is_rejected() {
    let err = toml_error(&ONE_MODULE.replace("[[0.0, 1.0]]", "[[1.0, -1.0]]"));
    assert!(
        matches!(
            err,
            Error::InvalidRange {
                lower: 1.0,
                upper: -1.0,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("[1, -1]"), "{err}");
}

/// docs/bad-input.md, ranges whose width overflows: finite ends whose width
/// overflows are refused at load (unchecked, they make NaN bounds in the
/// split, a panic in `f64::clamp`).
#[test]
fn a_range_too_wide_to_subtract_is_rejected() {
    let err = toml_error(&ONE_MODULE.replace("[[0.0, 1.0]]", "[[-1e308, 1e308]]"));
    assert!(
        matches!(err, Error::InvalidRange { lower, upper, .. } if lower == -1e308 && upper == 1e308),
        "{err:?}"
    );
    assert!(err.to_string().contains("too wide"), "{err}");
}

#[test]
fn a_range_count_other_than_the_dof_is_rejected() {
    let err = toml_error(&ONE_MODULE.replace("[[0.0, 1.0]]", "[[0.0, 1.0], [0.0, 2.0]]"));
    assert!(
        matches!(
            err,
            Error::RangeCount {
                dof_count: 1,
                found: 2,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("2 ranges"), "{err}");
}

#[test]
fn a_negative_mass_is_rejected_in_json() {
    let json = r#"{"modules": [{"label": "1", "kind": "rotary_zx", "mass_kg": -3.5}]}"#;
    let err = Catalog::from_json_str(json).unwrap_err();
    match &err {
        Error::InvalidMass { at, mass_kg } => {
            assert_eq!(*mass_kg, -3.5);
            assert_eq!((at.field, at.line), ("mass_kg", None));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("-3.5 kg"), "{err}");
}

#[test]
fn a_non_finite_mass_is_rejected() {
    let err = toml_error(&ONE_MODULE.replace("2.0\n", "nan\n"));
    match &err {
        Error::InvalidMass { at, mass_kg } => {
            assert!(mass_kg.is_nan());
            assert_eq!(at.line, Some(9));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("NaN kg"), "{err}");
}

#[test]
fn a_non_finite_offset_is_rejected() {
    let err = toml_error(&format!("{ONE_MODULE}end_effector_m = [0.0, inf, 0.0]\n"));
    match &err {
        Error::NonFinite { at, value } => {
            assert_eq!(*value, f64::INFINITY);
            assert_eq!((at.field, at.line), ("end_effector_m", Some(10)));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("inf"), "{err}");
}

/// docs/bad-input.md, huge rotation vectors: a rotation vector of 1e200 rad
/// is refused at load, naming slot, field and line (unchecked, it fails at
/// ranking as a NaN without any of them).
#[test]
fn a_slot_rotation_of_1e200_rad_is_refused_where_it_is_written() {
    let err = toml_error(&format!(
        "{ONE_MODULE}[[slots]]\nrotation_vector_rad = [1e200, 0.0, 0.0]\n"
    ));
    match &err {
        Error::RotationTooLarge { at, angle_rad, .. } => {
            assert_eq!(
                (at.table, at.index, at.field, at.line),
                ("slots", 0, "rotation_vector_rad", Some(11))
            );
            assert_eq!(*angle_rad, 1e200);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("slots[0]"), "{err}");
}

/// Found by the fuzzer (`search`, docs/fuzzing.md): a slot 3.4e239 m away
/// loaded, and the ranking's cost was +inf in an `Ok` result.
#[test]
fn a_slot_beyond_a_million_metres_is_refused_where_it_is_written() {
    let err = toml_error(&format!(
        "{ONE_MODULE}[[slots]]\ntranslation_m = [-2.875, -3.3923045523830294e239, -14.375]\n"
    ));
    match &err {
        Error::CoordinateTooLarge { at, value } => {
            assert_eq!(
                (at.table, at.index, at.field, at.line),
                ("slots", 0, "translation_m", Some(11))
            );
            assert_eq!(value[1], -3.3923045523830294e239);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("1e6 m"), "{err}");
}

/// The same bound for a module's offsets and a prismatic module's range
/// (a range is where a search starts its joints).
#[test]
fn module_lengths_beyond_a_million_metres_are_refused() {
    let err = toml_error(&format!("{ONE_MODULE}end_effector_m = [0.0, 0.0, 2e6]\n"));
    assert!(
        matches!(&err, Error::CoordinateTooLarge { at, .. } if at.field == "end_effector_m"),
        "{err:?}"
    );
    let err = toml_error(&format!(
        "{ONE_MODULE}centre_of_mass_m = [1e300, 0.0, 0.0]\n"
    ));
    assert!(
        matches!(&err, Error::CoordinateTooLarge { at, .. } if at.field == "centre_of_mass_m"),
        "{err:?}"
    );
    let err = toml_error(&ONE_MODULE.replace("[[0.0, 1.0]]", "[[0.0, 1e300]]"));
    match &err {
        Error::RangeTooLarge { at, dof, upper, .. } => {
            assert_eq!((at.field, *dof, *upper), ("ranges", 0, 1e300));
        }
        other => panic!("unexpected {other:?}"),
    }
}

/// A revolute range of ±1e20 rad loaded, and the ranking then failed as a
/// whole without naming the module: ranges in rad are bounded as rotations
/// are, ±1e3 rad, and refused where they are written.
#[test]
fn revolute_ranges_beyond_a_thousand_radians_are_refused_at_load() {
    let revolute = |range: &str| {
        ONE_MODULE
            .replace("prismatic", "revolute")
            .replace("[[0.0, 1.0]]", range)
    };
    let err = toml_error(&revolute("[[-1e20, 1e20]]"));
    match &err {
        Error::AngleRangeTooLarge { at, dof, lower, .. } => {
            assert_eq!((at.field, *dof, *lower), ("ranges", 0, -1e20));
        }
        other => panic!("unexpected {other:?}"),
    }
    let message = err.to_string();
    assert!(message.contains("line "), "{message}");
    assert!(
        message.contains("beyond the ±1e3 rad accepted"),
        "{message}"
    );
    // The bound itself is accepted.
    assert!(Catalog::from_toml_str(&revolute("[[-1e3, 1e3]]")).is_ok());
}

/// Found by the fuzzer (`search`, docs/fuzzing.md): a module of 1.4e306 kg
/// loaded, and the ranking's inertia cost was +inf in an `Ok` result.
#[test]
fn masses_and_inertias_beyond_their_bounds_are_refused() {
    let err = toml_error(&ONE_MODULE.replace("mass_kg = 2.0", "mass_kg = 1.382417209310497e306"));
    match &err {
        Error::MassTooLarge { at, mass_kg } => {
            assert_eq!(
                (at.field, at.line, *mass_kg),
                ("mass_kg", Some(9), 1.382417209310497e306)
            );
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("1e9 kg"), "{err}");
    assert!(Catalog::from_toml_str(&ONE_MODULE.replace("mass_kg = 2.0", "mass_kg = 1e9")).is_ok());
    let err = toml_error(&format!(
        "{ONE_MODULE}inertia_kg_m2 = [[1e22, 0.0, 0.0], [0.0, 1e22, 0.0], [0.0, 0.0, 1e22]]\n"
    ));
    assert!(
        matches!(&err, Error::InertiaTooLarge { at, value_kg_m2 } if at.field == "inertia_kg_m2" && *value_kg_m2 == 1e22),
        "{err:?}"
    );
}

/// docs/bad-input.md, huge but finite axes: an axis `[1e200, 0, 0]` is the
/// x axis (its norm overflows, so it is scaled before it is normalised).
#[test]
fn a_huge_axis_is_its_direction() {
    let catalog =
        Catalog::from_toml_str(&ONE_MODULE.replace("[[1.0, 0.0, 0.0]]", "[[1e200, 0.0, 0.0]]"))
            .unwrap();
    let axis = catalog.modules()[0].joints()[0].axis.into_inner();
    assert_eq!(axis, modik_geometry::nalgebra::Vector3::x());
}

#[test]
fn a_non_finite_slot_is_rejected() {
    let err = toml_error(&format!(
        "{ONE_MODULE}[[slots]]\ntranslation_m = [0.0, 0.0, nan]\n"
    ));
    match &err {
        Error::NonFinite { at, .. } => {
            assert_eq!(
                (at.table, at.index, at.field, at.line),
                ("slots", 0, "translation_m", Some(11))
            );
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("slots[0]"), "{err}");
}

#[test]
fn an_asymmetric_inertia_is_rejected() {
    let err = toml_error(&format!(
        "{ONE_MODULE}inertia_kg_m2 = [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n"
    ));
    match &err {
        Error::InvalidInertia {
            at,
            asymmetry_kg_m2,
            ..
        } => {
            assert_eq!(*asymmetry_kg_m2, 0.5);
            assert_eq!(at.field, "inertia_kg_m2");
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("5e-1"), "{err}");
}

#[test]
fn an_inertia_with_a_negative_principal_moment_is_rejected() {
    let err = toml_error(&format!(
        "{ONE_MODULE}inertia_kg_m2 = [[1.0, 0.0, 0.0], [0.0, -2.0, 0.0], [0.0, 0.0, 1.0]]\n"
    ));
    assert!(
        matches!(err, Error::InvalidInertia { min_principal_kg_m2, .. } if min_principal_kg_m2 == -2.0),
        "{err:?}"
    );
    assert!(err.to_string().contains("-2e0"), "{err}");
}

#[test]
fn a_prismatic_module_without_axes_is_rejected() {
    let err = toml_error("[[modules]]\nlabel = \"1\"\nkind = \"prismatic\"\n");
    assert!(
        matches!(
            err,
            Error::AxisCount {
                kind: ModuleKind::Prismatic,
                found: 0,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("got 0"), "{err}");
}

#[test]
fn a_rotary_module_with_axes_is_rejected() {
    let err =
        toml_error("[[modules]]\nlabel = \"4\"\nkind = \"rotary_zx\"\naxes = [[1.0, 0.0, 0.0]]\n");
    match &err {
        Error::AxisCount {
            at,
            kind: ModuleKind::RotaryZx,
            found: 1,
        } => assert_eq!(at.line, Some(4)),
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("takes no axes, got 1"), "{err}");
}

#[test]
fn a_zero_axis_is_rejected() {
    let err = toml_error(&ONE_MODULE.replace("[[1.0, 0.0, 0.0]]", "[[0.0, 0.0, 0.0]]"));
    assert!(
        matches!(
            err,
            Error::ZeroAxis {
                dof: 0,
                axis: [0.0, 0.0, 0.0],
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("axis 0"), "{err}");
}

#[test]
fn a_label_with_punctuation_is_rejected() {
    let err = toml_error(&ONE_MODULE.replace("label = \"1\"", "label = \"1-2\""));
    match &err {
        Error::InvalidLabel { at, label } => {
            assert_eq!(label, "1-2");
            assert_eq!(at.line, Some(5));
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("'1-2'"), "{err}");
}

#[test]
fn a_catalog_without_modules_is_rejected() {
    let err = Catalog::from_json_str(r#"{"modules": []}"#).unwrap_err();
    assert_eq!(err, Error::EmptyCatalog);
    assert!(err.to_string().contains("got 0"), "{err}");
}

#[test]
fn the_readme_example_catalog_loads() {
    let readme = include_str!("../README.md");
    let start = readme.find("```toml\n").expect("README has a TOML example") + "```toml\n".len();
    let end = start + readme[start..].find("```").expect("the block is closed");
    let catalog = Catalog::from_toml_str(&readme[start..end]).unwrap();
    let reference = Catalog::three_stage_robot();
    assert_eq!(catalog.len(), 2);
    assert_eq!(catalog.slot(0), reference.slot(0));
    for (example, built_in) in catalog.modules().iter().zip(reference.modules()) {
        assert_eq!(example.joints(), built_in.joints());
        assert_eq!(example.end_effector_m(), built_in.end_effector_m());
    }
}
