//! Merging parts that were edited or forged: a part is data from another
//! machine, and every class of forgery is refused naming the part, the
//! result's position and index, the field and the value.

use modik_modular::Catalog;
use modik_search::{
    Metrics, PartDocument, RankingInputs, SearchSettings, Shard, Verify, merge_parts, search,
    search_shard,
};

use super::curved;

/// The simple robot's two parts (64 configurations) under `settings`, read
/// back from their JSON as `part-0.json` and `part-1.json`.
fn simple_parts(settings: &SearchSettings) -> Vec<(String, PartDocument)> {
    let catalog = Catalog::simple_robot();
    let path = curved(0.1);
    (0..2)
        .map(|index| {
            let shard = Shard::new(index, 2).expect("shard 0 or 1 of 2");
            let part = search_shard(&catalog, &path, settings, shard, &mut |_| {})
                .expect("the simple robot ranks");
            let inputs = RankingInputs {
                catalog: &catalog,
                catalog_source: "built-in simple robot",
                path: &path,
                path_source: "curved-sinusoid at dt = 0.1",
                settings,
            };
            let text = PartDocument::new(&inputs, part)
                .to_json()
                .expect("a part is written");
            let read = PartDocument::from_json(&text).expect("a part is read back");
            (format!("part-{index}.json"), read)
        })
        .collect()
}

/// Merges `parts` keeping `top`, expecting a refusal whose message names
/// every one of `names`.
#[track_caller]
fn assert_refused(parts: Vec<(String, PartDocument)>, top: Option<usize>, names: &[&str]) {
    match merge_parts(parts, top) {
        Ok(merged) => panic!(
            "merged, expected a refusal naming {names:?}; first result: {:?}",
            merged.ranking.results.first().map(|r| &r.evaluation.label)
        ),
        Err(error) => {
            let message = error.to_string();
            for name in names {
                assert!(message.contains(name), "`{message}` does not name `{name}`");
            }
        }
    }
}

/// The numbers of a configuration that follows the path perfectly at no
/// cost: what a forger would claim.
fn perfect(like: &Metrics) -> Metrics {
    let mut metrics = *like;
    metrics.cost = 0.0;
    metrics.cost_terms.actuation = 0.0;
    metrics.cost_terms.inertia = 0.0;
    metrics.cost_terms.error = 0.0;
    metrics.mean_error_m = 0.0;
    metrics.max_error_m = 0.0;
    metrics.rms_error_m = 0.0;
    metrics.one_norm_error_m = 0.0;
    metrics.reachable = true;
    metrics.fraction_followed = 1.0;
    metrics.first_off_path_sample = None;
    metrics
}

/// The command line's settings for the simple robot: every configuration
/// verified, feasibility first, the path in the base frame.
fn verify_all() -> SearchSettings {
    let settings = SearchSettings::for_catalog(&Catalog::simple_robot());
    assert_eq!(settings.verify, Verify::All);
    settings
}

/// What the merged ranking calls verified is the merge's own tracking:
/// forged `verified` numbers are refused, under `verify all` (where the
/// parts verify) and under `verify best K` (where they do not, and a
/// result past the best K kept them as verified).
#[test]
fn forged_verified_numbers_are_recomputed_not_copied() {
    let mut parts = simple_parts(&verify_all());
    // Part 1's worst, forged to follow the path perfectly at no cost.
    let worst = parts[1]
        .1
        .part
        .results
        .last_mut()
        .expect("part 1 has results");
    let verified = worst.verified.as_mut().expect("verify all verifies");
    *verified = perfect(verified);
    let index = worst.index.to_string();
    assert_refused(parts, None, &["part-1.json", &index, "verified"]);

    let mut parts = simple_parts(&SearchSettings::simple_robot());
    let last = parts[1]
        .1
        .part
        .results
        .last_mut()
        .expect("part 1 has results");
    last.verified = Some(perfect(&last.screen));
    let index = last.index.to_string();
    assert_refused(parts, None, &["part-1.json", &index, "verified"]);
}

/// A forged screen cost is refused: one that its own cost terms do not
/// give, and one forged with its terms (which ranks it first), which the
/// merge's own evaluation of the best does not reproduce.
#[test]
fn a_forged_cost_is_refused() {
    let mut parts = simple_parts(&SearchSettings::simple_robot());
    let last = parts[1]
        .1
        .part
        .results
        .last_mut()
        .expect("part 1 has results");
    last.screen.cost = 0.0;
    let index = last.index.to_string();
    assert_refused(parts, None, &["part-1.json", &index, "cost"]);

    let mut parts = simple_parts(&SearchSettings::simple_robot());
    let results = &mut parts[1].1.part.results;
    let mut forged = results.pop().expect("part 1 has results");
    forged.screen = perfect(&forged.screen);
    let index = forged.index.to_string();
    results.insert(0, forged);
    assert_refused(parts, None, &["part-1.json", "result 0", &index, "cost"]);
}

/// A part relabelled as another shard is refused: by its range, and where
/// the range is forged too, by its results' indices, which lie outside it.
#[test]
fn a_relabelled_shard_is_refused() {
    let parts = simple_parts(&SearchSettings::simple_robot());
    let mut copy = parts[0].clone();
    copy.0 = "part-1.json".to_owned();
    copy.1.part.shard.index = 1;
    copy.1.part.covered = 64 - parts[0].1.part.covered;
    let forged = vec![parts[0].clone(), copy.clone()];
    assert_refused(forged, None, &["part-1.json", "range", "0..32"]);

    copy.1.part.range = 32..64;
    let index = copy.1.part.results[0].index.to_string();
    assert_refused(
        vec![parts[0].clone(), copy],
        None,
        &["part-1.json", "result 0", &index],
    );
}

/// More results than a part can hold, and a result given twice, are
/// refused.
#[test]
fn results_beyond_the_pool_or_repeated_are_refused() {
    let mut parts = simple_parts(&SearchSettings::simple_robot());
    let results = &mut parts[1].1.part.results;
    let copies: Vec<_> = results.iter().cycle().take(200_000).cloned().collect();
    results.extend(copies);
    let count = results.len().to_string();
    assert_eq!(count, "200032");
    assert_refused(parts, None, &["part-1.json", "results", &count]);

    let mut parts = simple_parts(&SearchSettings::simple_robot());
    let results = &mut parts[1].1.part.results;
    let repeated = results[0].clone();
    let index = repeated.index.to_string();
    *results.last_mut().expect("part 1 has results") = repeated;
    assert_refused(parts, None, &["part-1.json", &index, "twice"]);
}

/// A forged field: its name, the value written, and how it is written.
type MetricsForgery = (&'static str, &'static str, fn(&mut Metrics));

/// A forged field of an evaluation: its name and how it is written.
type EvaluationForgery = (&'static str, fn(&mut modik_search::Evaluation));

/// Numbers outside what they can be (a negative cost or error, a fraction
/// above 1) are refused naming the field and the value.
#[test]
fn numbers_outside_their_domain_are_refused() {
    let forgeries: [MetricsForgery; 5] = [
        ("cost", "-1", |m| m.cost = -1.0),
        ("actuation", "-1", |m| m.cost_terms.actuation = -1.0),
        ("mean error", "-5", |m| m.mean_error_m = -5.0),
        ("max error", "-5", |m| m.max_error_m = -5.0),
        ("fraction followed", "1.5", |m| m.fraction_followed = 1.5),
    ];
    for (field, value, forge) in forgeries {
        let mut parts = simple_parts(&SearchSettings::simple_robot());
        let result = &mut parts[1].1.part.results[3];
        forge(&mut result.screen);
        let index = result.index.to_string();
        assert_refused(
            parts,
            None,
            &["part-1.json", "result 3", &index, field, value],
        );
    }
}

/// A label, `evaluated_as` or module count that the configuration does not
/// give is refused.
#[test]
fn labels_come_from_the_configurations() {
    let forgeries: [EvaluationForgery; 3] = [
        ("label", |e| e.label = "(9)".to_owned()),
        ("evaluated_as", |e| e.evaluated_as = "(9)".to_owned()),
        ("modules", |e| e.modules += 1),
    ];
    for (field, forge) in forgeries {
        let mut parts = simple_parts(&SearchSettings::simple_robot());
        let result = &mut parts[0].1.part.results[2];
        forge(result);
        let index = result.index.to_string();
        assert_refused(parts, None, &["part-0.json", "result 2", &index, field]);
    }
}

/// Counts that cannot be a part's (more evaluations than its range holds),
/// or whose sum wraps, are refused.
#[test]
fn counts_are_checked_and_summed_without_wrapping() {
    let mut parts = simple_parts(&SearchSettings::simple_robot());
    for (_, part) in &mut parts {
        part.part.evaluated = u64::MAX / 2 + 1;
    }
    assert_refused(parts, None, &["part-0.json", "evaluated"]);
}

/// `top = 0` is refused, asked for or in the parts' settings.
#[test]
fn top_zero_is_refused() {
    assert_refused(
        simple_parts(&SearchSettings::simple_robot()),
        Some(0),
        &["top 0"],
    );
    let mut parts = simple_parts(&SearchSettings::simple_robot());
    for (_, part) in &mut parts {
        part.settings.top = 0;
    }
    assert_refused(parts, None, &["top 0"]);
}

/// Honest parts under `verify all` merge to the search exactly: the merge
/// tracks again what it calls verified, and gets the same numbers.
#[test]
fn honest_parts_verified_again_equal_the_search() {
    let settings = verify_all();
    let merged = merge_parts(simple_parts(&settings), None).expect("honest parts merge");
    let whole = search(&Catalog::simple_robot(), &curved(0.1), &settings).expect("it ranks");
    assert_eq!(merged.ranking.results, whole.results);
    assert_eq!(merged.ranking.verified, whole.verified);
}
