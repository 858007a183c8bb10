//! Every bad input is a typed error naming module, element and field.
#![allow(clippy::unwrap_used, missing_docs)]

use modik_timor::{Assembly, Database, Error, Science2019, Science2019Options};
use serde_json::{Value, json};

fn sample() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/timor/geometric_primitive_modules/modules.json"
    );
    // serde_json reads no bare `Infinity`; the database reader takes the
    // string as well.
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace(": Infinity", ": \"Infinity\"");
    serde_json::from_str(&text).unwrap()
}

/// The module with ID `id` in `db`.
fn module<'a>(db: &'a mut Value, id: &str) -> &'a mut Value {
    db["modules"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|m| m["header"]["ID"] == id)
        .unwrap()
}

fn read(db: &Value) -> Result<Database, Error> {
    Database::from_json_str(&db.to_string())
}

fn message_names(error: &Error, parts: &[&str]) {
    let message = error.to_string();
    for part in parts {
        assert!(message.contains(part), "'{message}' does not name {part}");
    }
}

#[test]
fn the_samples_read() {
    let db = read(&sample()).unwrap();
    assert_eq!(db.modules().len(), 10);
    // Collision geometry is kept as data.
    let base = db.module("base").unwrap();
    assert_eq!(base.bodies[0].collision.as_ref().unwrap()[0]["type"], "box");
}

#[test]
fn unknown_body_in_a_joint() {
    let mut db = sample();
    module(&mut db, "J2")["joints"][0]["child"] = json!("nowhere");
    let error = read(&db).unwrap_err();
    assert!(matches!(error, Error::UnknownBody { .. }), "{error}");
    message_names(&error, &["'J2'", "joint 'Revolute'", "`child`", "nowhere"]);
}

#[test]
fn a_body_reached_twice() {
    let mut db = sample();
    let j2 = module(&mut db, "J2");
    let mut second = j2["joints"][0].clone();
    second["ID"] = json!("Again");
    j2["joints"].as_array_mut().unwrap().push(second);
    let error = read(&db).unwrap_err();
    assert!(matches!(error, Error::BodyReachedTwice { .. }), "{error}");
    message_names(&error, &["'J2'", "'Again'"]);
}

#[test]
fn a_body_no_joint_reaches() {
    let mut db = sample();
    module(&mut db, "J2")["joints"] = json!([]);
    let error = read(&db).unwrap_err();
    assert!(matches!(error, Error::BodyUnreached { .. }), "{error}");
}

#[test]
fn non_orthonormal_pose() {
    let mut db = sample();
    // A shear of 1e-6, far beyond the 1e-9 accepted.
    module(&mut db, "J1")["joints"][0]["poseParent"][0][1] = json!(1e-6);
    let error = read(&db).unwrap_err();
    assert!(matches!(error, Error::NotHomogeneous { .. }), "{error}");
    message_names(&error, &["'J1'", "joint 'Prismatic'", "`poseParent`"]);
    // Within the tolerance it reads.
    module(&mut db, "J1")["joints"][0]["poseParent"][0][1] = json!(1e-12);
    read(&db).unwrap();
}

#[test]
fn a_bad_last_row() {
    let mut db = sample();
    module(&mut db, "eef")["bodies"][0]["connectors"][0]["pose"][3][2] = json!(0.5);
    let error = read(&db).unwrap_err();
    assert!(matches!(error, Error::NotHomogeneous { .. }), "{error}");
    message_names(
        &error,
        &["'eef'", "connector 'end-effector' of body 'EEF'", "`pose`"],
    );
}

#[test]
fn nan_in_python_json() {
    // Python's json writes NaN as a bare word.
    let text = sample()
        .to_string()
        .replacen("0.3377840421139745", "NaN", 1);
    let error = Database::from_json_str(&text).unwrap_err();
    assert!(matches!(error, Error::NonFinite { .. }), "{error}");
    message_names(&error, &["'J1'", "body 'J1_distal'", "`mass`"]);
}

#[test]
fn infinity_where_it_means_unlimited_and_where_it_cannot() {
    // The sample's own `peakTorque: Infinity` reads (unlimited).
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/timor/geometric_primitive_modules/modules.json"
    ))
    .unwrap();
    assert!(text.contains("Infinity"));
    let db = Database::from_json_str(&text).unwrap();
    assert!(
        db.module("J1").unwrap().joints[0]
            .limits
            .torque
            .is_infinite()
    );
    // A bare word inside a string stays a string.
    let mut named = sample();
    module(&mut named, "J1")["header"]["name"] = json!("Infinity NaN");
    let db = read(&named).unwrap();
    assert_eq!(db.module("J1").unwrap().header.name, "Infinity NaN");
    // An infinite inertia is refused.
    let mut bad = sample();
    module(&mut bad, "J1")["bodies"][0]["inertia"][0][0] = json!("Infinity");
    let error = read(&bad).unwrap_err();
    assert!(matches!(error, Error::NonFinite { .. }), "{error}");
    message_names(&error, &["`inertia`"]);
}

#[test]
fn missing_and_unknown_fields() {
    let mut db = sample();
    module(&mut db, "J1")["bodies"][1]
        .as_object_mut()
        .unwrap()
        .remove("mass");
    let error = read(&db).unwrap_err();
    assert!(matches!(error, Error::Shape { .. }), "{error}");
    message_names(&error, &["'J1'", "bodies[1]", "mass"]);
    let mut db = sample();
    module(&mut db, "base")["bodies"][0]["colour"] = json!("red");
    let error = read(&db).unwrap_err();
    message_names(&error, &["'base'", "bodies[0]", "colour"]);
    let mut db = sample();
    module(&mut db, "J2")["joints"][0]["type"] = json!("spherical");
    let error = read(&db).unwrap_err();
    message_names(&error, &["'J2'", "joints[0].type", "spherical"]);
}

#[test]
fn duplicates_and_passive_joints() {
    let mut db = sample();
    module(&mut db, "J2")["header"]["ID"] = json!("J1");
    assert!(matches!(
        read(&db).unwrap_err(),
        Error::DuplicateModule { what: "ID", .. }
    ));
    let mut db = sample();
    let id = module(&mut db, "J2")["bodies"][0]["connectors"][0]["ID"].clone();
    module(&mut db, "J2")["bodies"][1]["connectors"][0]["ID"] = id;
    assert!(matches!(
        read(&db).unwrap_err(),
        Error::DuplicateElement {
            kind: "connector",
            ..
        }
    ));
    let mut db = sample();
    module(&mut db, "J2")["joints"][0]["passive"] = json!(true);
    let error = read(&db).unwrap_err();
    assert!(matches!(error, Error::PassiveJoint { .. }), "{error}");
    let mut db = sample();
    module(&mut db, "J2")["joints"][0]["limits"]["positionLower"] = json!(4.0);
    assert!(matches!(
        read(&db).unwrap_err(),
        Error::InvertedLimits { .. }
    ));
}

#[test]
fn more_than_two_connectors_on_a_serial_path() {
    let mut db = sample();
    let link = module(&mut db, "i_15");
    let mut third = link["bodies"][0]["connectors"][1].clone();
    third["ID"] = json!("8-2");
    link["bodies"][0]["connectors"]
        .as_array_mut()
        .unwrap()
        .push(third);
    let db = read(&db).unwrap();
    let error = Assembly::from_ids(&db, &["base", "J2", "i_15", "J2", "eef"]).unwrap_err();
    assert!(
        matches!(error, Error::TooManyConnectors { count: 3, .. }),
        "{error}"
    );
    message_names(&error, &["'i_15'", "8-2"]);
    let error = Science2019::new(&db, Science2019Options::default()).unwrap_err();
    assert!(matches!(error, Error::NotSerial { .. }), "{error}");
}

#[test]
fn an_assembly_is_named_by_its_label_or_by_commas() {
    let mut json = sample();
    let db = read(&json).unwrap();
    let by_ids = Assembly::from_ids(&db, &["base", "J2", "i_15", "J2", "eef"]).unwrap();
    let label = by_ids.label(&db);
    assert_eq!(label, "base-J2-i_15-J2-eef");
    assert_eq!(Assembly::parse(&db, &label).unwrap(), by_ids);
    assert_eq!(
        Assembly::parse(&db, "base, J2,i_15,J2,eef").unwrap(),
        by_ids
    );
    let error = Assembly::parse(&db, "base-J9-eef").unwrap_err();
    assert!(
        matches!(&error, Error::UnknownAssemblyModule { id, dashed_ids: false, .. } if id == "J9"),
        "{error}"
    );
    message_names(&error, &["'J9'", "'base-J9-eef'"]);
    // An ID that holds a '-' cannot be told from two: the message says how
    // to name it.
    module(&mut json, "i_15")["header"]["ID"] = json!("i-15");
    let db = read(&json).unwrap();
    let error = Assembly::parse(&db, "base-J2-i-15-J2-eef").unwrap_err();
    message_names(&error, &["'i'", "separate the IDs by ','"]);
    assert_eq!(
        Assembly::parse(&db, "base,J2,i-15,J2,eef")
            .unwrap()
            .label(&db),
        "base-J2-i-15-J2-eef"
    );
}

#[test]
fn assemblies_that_do_not_join() {
    let db = read(&sample()).unwrap();
    // The end effector's connector is no base connector.
    assert!(matches!(
        Assembly::from_ids(&db, &["eef"]).unwrap_err(),
        Error::BaseConnector { count: 0, .. }
    ));
    // After the end effector nothing follows.
    assert!(matches!(
        Assembly::from_ids(&db, &["base", "eef", "J1"]).unwrap_err(),
        Error::Connection { position: 2, .. }
    ));
    assert!(matches!(
        Assembly::from_ids(&db, &["base", "J9"]).unwrap_err(),
        Error::UnknownModule { .. }
    ));
    assert!(matches!(
        Science2019::new(&db, Science2019Options::exactly(2)).and_then(|s| s.get(5000)),
        Err(Error::IndexOutOfRange { count: 1036, .. })
    ));
    assert!(matches!(
        Science2019::new(
            &db,
            Science2019Options {
                min_dof: 3,
                max_dof: 2,
                ..Science2019Options::default()
            }
        )
        .unwrap_err(),
        Error::Options(_)
    ));
}
