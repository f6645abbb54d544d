//! Pass two spliced from the fragments of `main`'s parts (as the editor
//! runs it) gives exactly the program, and the diagnostics, that
//! emitting `main` directly gives (as `mimic compile` runs it): on every
//! example and conformance program, and on generated long programs.

use std::path::Path;

use mimic_analysis::assemble::{layout_items, part_fragments, resolve_program};
use mimic_analysis::config::Config;
use mimic_analysis::fragment::{PartFragments, TopContext, fragment_item};
use mimic_analysis::item::item_index;
use mimic_analysis::names::UseGraph;
use mimic_analysis::timing::{Timed, Unit};
use mimic_analysis::{ItemBody, NoFiles, analyze};
use proptest::prelude::*;

/// Pass two of `text` emitted directly, then spliced, and how many of
/// the parts' actions had a fragment.
fn both_ways(text: &str) -> (Timed, Timed, usize) {
    let config = Config::default();
    let parse = mimic_syntax::parse(text);
    let analysis = analyze(text, &parse, &config, &NoFiles);
    let items = &analysis.items;
    let defs = &analysis.definitions;
    let bodies: Vec<&ItemBody> = analysis.bodies.iter().map(|b| &**b).collect();
    let graph = UseGraph::new(defs, &analysis.uses);
    let layouts = layout_items(items, &bodies, defs, &graph);
    let unit = |item| Unit {
        body: bodies[item_index(item)],
        layout: &layouts[item_index(item)],
    };
    let direct = resolve_program(
        items.main(),
        items.parts(),
        &unit,
        &|_, _| None,
        defs,
        &config,
    );
    let context = items
        .main()
        .map(|main| TopContext::of_main(bodies[item_index(main)]))
        .unwrap_or_default();
    let fragments: Vec<PartFragments> = items
        .parts()
        .iter()
        .map(|&part| {
            let of_part = |item| unit(if item == fragment_item() { part } else { item });
            part_fragments(&of_part, defs, context)
        })
        .collect();
    let kept = fragments.iter().map(PartFragments::kept).sum();
    let spliced = resolve_program(
        items.main(),
        items.parts(),
        &unit,
        &|part, index| fragments.get(part as usize)?.get(index),
        defs,
        &config,
    );
    (direct, spliced, kept)
}

#[test]
fn every_example_and_conformance_program_splices_to_its_program() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut checked = 0;
    for dir in ["examples", "tests/conformance/cases"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap().flatten() {
            let path = entry.path();
            if path.extension().is_none_or(|e| e != "mimic") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let (direct, spliced, _) = both_ways(&text);
            assert_eq!(direct, spliced, "{}", path.display());
            checked += 1;
        }
    }
    assert!(checked > 40, "only {checked} programs found");
}

/// Actions of every kind, with the parameters that change pass two:
/// shapes and blends inherited, negative alignments (some start before
/// 0), elastic oscillations, connects, keyframes and macro uses.
const ACTIONS: &[&str] = &[
    "jaw <in=0.5, out=0.5, value=0.3>;",
    "jaw <in=1, hold=2, value=0.1, connect>;",
    "smile <hold=1, value=0.4, connect, overwrite>;",
    "[ blink; brow <in=0.2, value=0.4>; ]",
    "blink;",
    "twice <right>;",
    "brow <left=-1, hold=2, value=1>;",
    "brow <right=-0.5, hold=1, value=0.2>;",
    "eyelid <min=0.3, max=0.4, freq=0.25, sin>;",
    "eyelid <duration=2, freq=2, min=0, max=1>;",
    "brow <linear, right=1.2> (0 0.9 1.9; 0.1 0.4 -0.5;)",
    "<exp, average> { jaw <in=1, value=1>; smile <out=1, value=0.5>; }",
    "<left=-0.5> [ jaw <hold=1, value=1>; eyelid <min=0, max=1, freq=1>; ]",
    "jaw <value=0.2>;",
];

const MAINS: &[&str] = &[
    "main {",
    "main [",
    "main <sin, average> {",
    "main <left=-0.5> [",
    "main <log> [",
];

fn program(main: usize, actions: &[usize]) -> String {
    let mut text = String::from(
        "def blink { eyelid <in=0.1, out=0.1, value=1>; }\n\
         def twice { blink; [ blink; jaw <in=0.2, value=0.3>; ] }\n",
    );
    text.push_str(MAINS[main]);
    text.push('\n');
    for &a in actions {
        text.push_str("  ");
        text.push_str(ACTIONS[a]);
        text.push('\n');
    }
    text.push_str(if MAINS[main].ends_with('{') {
        "}\n"
    } else {
        "]\n"
    });
    text
}

#[test]
fn a_long_program_is_spliced_from_fragments() {
    let actions: Vec<usize> = (0..400).map(|i| (i * 7) % ACTIONS.len()).collect();
    let (direct, spliced, kept) = both_ways(&program(0, &actions));
    assert!(direct.program.is_some());
    assert_eq!(direct, spliced);
    // Half the actions were copied (the others start before 0 at start
    // 0, or are elastic): the fragments were used.
    assert!(kept >= actions.len() / 2, "{kept} fragments");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn generated_programs_splice_to_their_program(
        main in 0..MAINS.len(),
        actions in prop::collection::vec(0..ACTIONS.len(), 0..80),
    ) {
        let text = program(main, &actions);
        let (direct, spliced, _) = both_ways(&text);
        prop_assert_eq!(direct, spliced, "{}", text);
    }
}
