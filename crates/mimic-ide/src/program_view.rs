//! A program as a live preview sees it: its text, its resolved program, its
//! profile, its sampling options and its errors, all at one revision.

use std::collections::BTreeMap;
use std::sync::Arc;

use mimic_analysis::{Name, ParameterInfo, ResolvedProgram};
use mimic_tracks::Options;

use mimic_analysis::ItemKind;

use crate::db::text_of;
use crate::semantics::analysis;
use crate::{Cancellable, FileId, IdeDiagnostic, Severity, Snapshot};

/// A program at one revision, for previews that draw it.
#[derive(Clone, Debug)]
pub struct ProgramView {
    /// The text of the program.
    pub text: Arc<str>,
    /// The resolved program, when `main` has a group that can be timed.
    pub program: Option<ResolvedProgram>,
    /// The errors (not warnings) in source order; the preview shows the first.
    pub errors: Vec<IdeDiagnostic>,
    /// How to sample (rate and tolerance of the project and settings).
    pub options: Options,
    /// The profile in force, if any.
    pub profile: Option<String>,
    /// The parameters the configuration knows, with their ranges.
    pub parameters: BTreeMap<Name, ParameterInfo>,
    /// Every `def` macro: its name and the byte range of the definition.
    pub macros: Vec<(Name, (u32, u32))>,
    /// By timeline entry: the byte range of the text it comes from.
    pub entry_ranges: Vec<(u32, u32)>,
    /// By timeline entry: its first and last lines (1-based, as `mimic
    /// timeline` counts them).
    pub entry_lines: Vec<(u32, u32)>,
}

impl Snapshot {
    /// The program of `file` with everything a preview needs.
    pub fn program_view(&self, file: FileId) -> Cancellable<ProgramView> {
        self.with(
            file,
            || ProgramView {
                text: Arc::from(""),
                program: None,
                errors: Vec::new(),
                options: Options::default(),
                profile: None,
                parameters: BTreeMap::new(),
                macros: Vec::new(),
                entry_ranges: Vec::new(),
                entry_lines: Vec::new(),
            },
            |db, f| {
                let analysis = analysis(db, f);
                let errors = crate::diagnostics::diagnostics(db, f)
                    .iter()
                    .filter(|d| d.severity == Severity::Error)
                    .cloned()
                    .collect();
                let config = &analysis.config.config;
                let text = text_of(db, f);
                let lines = mimic_analysis::LineIndex::new(&text);
                let timeline = analysis.program().map_or(&[][..], |p| &p.timeline[..]);
                let map = &analysis.source_map;
                ProgramView {
                    entry_ranges: timeline.iter().map(|e| map.entry_range(e)).collect(),
                    entry_lines: timeline
                        .iter()
                        .map(|e| map.entry_lines(e, &lines))
                        .collect(),
                    text,
                    program: analysis.program().cloned(),
                    errors,
                    options: Options::from_config(config),
                    profile: config.profile.clone(),
                    parameters: config.parameters.clone(),
                    macros: analysis
                        .definitions
                        .list
                        .iter()
                        .filter(|(_, d)| d.kind == ItemKind::Macro)
                        .map(|(id, d)| (d.name.clone(), analysis.def_range(id)))
                        .collect(),
                }
            },
        )
    }
}
