//! Configurations: labels, validation and enumeration.
#![allow(clippy::unwrap_used, missing_docs)]

use modik_modular::{
    Catalog, CatalogDescription, Configuration, Configurations, Error, LabelStyle,
    ModuleDescription, configuration_count,
};

#[test]
fn the_count_formula_gives_the_papers_numbers() {
    assert_eq!(configuration_count(0), Some(0));
    assert_eq!(configuration_count(1), Some(1));
    assert_eq!(configuration_count(3), Some(15));
    assert_eq!(configuration_count(4), Some(64));
    assert_eq!(configuration_count(10), Some(9_864_100));
}

#[test]
fn the_count_formula_reports_overflow() {
    // Σ 21!/(21−k)! ≈ e · 21! ≈ 1.4e20 exceeds u64::MAX ≈ 1.8e19.
    assert!(configuration_count(20).is_some());
    assert_eq!(configuration_count(21), None);
}

#[test]
fn a_pool_of_ten_is_enumerated_lazily_with_an_exact_size() {
    let mut configurations = Configurations::new(10);
    assert_eq!(configurations.size_hint(), (9_864_100, Some(9_864_100)));
    let first = configurations.next().unwrap();
    assert_eq!(first.indices(), [0]);
    assert_eq!(configurations.size_hint().0, 9_864_099);
}

#[test]
fn enumeration_goes_by_size_then_lexicographically() {
    let catalog = Catalog::simple_robot();
    let labels: Vec<String> = catalog
        .configurations()
        .map(|c| c.label(&catalog, LabelStyle::Compact))
        .collect();
    assert_eq!(labels.len(), 64);
    assert_eq!(&labels[..6], ["(1)", "(2)", "(3)", "(4)", "(12)", "(13)"]);
    assert_eq!(labels[63], "(4321)");
    assert!(labels.windows(2).all(|w| w[0].len() <= w[1].len()));
}

#[test]
fn an_exhausted_enumeration_stays_exhausted() {
    let mut configurations = Configurations::new(2);
    assert_eq!(configurations.by_ref().count(), 4);
    assert!(configurations.next().is_none());
    assert!(configurations.next().is_none());
    assert!(Configurations::new(0).next().is_none());
}

#[test]
fn labels_follow_the_paper() {
    let simple = Catalog::simple_robot();
    let c = Configuration::parse(&simple, "(1234)").unwrap();
    assert_eq!(c.indices(), [0, 1, 2, 3]);
    assert_eq!(c.label(&simple, LabelStyle::Compact), "(1234)");
    let three = Catalog::three_stage_robot();
    let c = Configuration::parse(&three, "(3-1-2)").unwrap();
    assert_eq!(c.indices(), [2, 0, 1]);
    assert_eq!(c.label(&three, LabelStyle::Dashed), "(3-1-2)");
    assert_eq!(Configuration::parse(&three, "1-2-3").unwrap().len(), 3);
    assert_eq!(
        Configuration::parse(&simple, "41").unwrap().indices(),
        [3, 0]
    );
}

/// A pool of massless revolute modules labelled `labels`.
fn pool(labels: &[&str]) -> Catalog {
    let modules = labels
        .iter()
        .map(|label| ModuleDescription {
            label: (*label).to_owned(),
            kind: "revolute".to_owned(),
            axes: Some(vec![[0.0, 0.0, 1.0]]),
            ranges: None,
            mass_kg: 0.0,
            inertia_kg_m2: [[0.0; 3]; 3],
            centre_of_mass_m: [0.0; 3],
            end_effector_m: [0.0; 3],
        })
        .collect();
    Catalog::from_description(CatalogDescription {
        name: "labels".to_owned(),
        slots: Vec::new(),
        modules,
    })
    .unwrap()
}

/// A label without dashes has one reading: the module of that label when
/// the catalog has one, else one module per character. So a one-module
/// configuration of a multi-character label can be named, and `a-b` is
/// always the two modules.
#[test]
fn a_label_without_dashes_is_one_module_when_the_catalog_has_it() {
    let catalog = pool(&["a", "b", "ab"]);
    for text in ["ab", "(ab)", " ab "] {
        assert_eq!(
            Configuration::parse(&catalog, text).unwrap().indices(),
            [2],
            "{text}"
        );
    }
    assert_eq!(
        Configuration::parse(&catalog, "a-b").unwrap().indices(),
        [0, 1]
    );
    assert_eq!(
        Configuration::parse(&catalog, "ba").unwrap().indices(),
        [1, 0]
    );
    let alone = pool(&["left", "right"]);
    assert_eq!(
        Configuration::parse(&alone, "right").unwrap().indices(),
        [1]
    );
    assert_eq!(
        Configuration::parse(&alone, "(left-right)")
            .unwrap()
            .indices(),
        [0, 1]
    );
    // Neither reading: the first character not a label is named.
    let err = Configuration::parse(&alone, "rightleft").unwrap_err();
    assert_eq!(
        err,
        Error::UnknownModule {
            text: "rightleft".into(),
            label: "r".into()
        }
    );
}

#[test]
fn an_unknown_label_is_named() {
    let err = Configuration::parse(&Catalog::simple_robot(), "(1235)").unwrap_err();
    assert_eq!(
        err,
        Error::UnknownModule {
            text: "(1235)".into(),
            label: "5".into()
        }
    );
    assert!(err.to_string().contains("'5'"), "{err}");
}

#[test]
fn a_repeated_module_is_rejected() {
    let err = Configuration::parse(&Catalog::simple_robot(), "(1231)").unwrap_err();
    assert_eq!(
        err,
        Error::RepeatedModule {
            label: "1".into(),
            first: 0,
            second: 3
        }
    );
    assert!(err.to_string().contains("positions 0 and 3"), "{err}");
}

#[test]
fn an_empty_configuration_is_rejected() {
    let err = Configuration::new(&Catalog::simple_robot(), Vec::new()).unwrap_err();
    assert_eq!(err, Error::EmptyConfiguration);
    assert!(err.to_string().contains("got 0"), "{err}");
}

#[test]
fn an_index_beyond_the_catalog_is_rejected() {
    let err = Configuration::new(&Catalog::three_stage_robot(), vec![0, 7]).unwrap_err();
    assert_eq!(
        err,
        Error::ModuleIndexOutOfRange {
            position: 1,
            index: 7,
            count: 3
        }
    );
    assert!(err.to_string().contains("index 7"), "{err}");
}
