//! The outputs of a program: tracks, timeline, plot (for editor commands).

use std::sync::Arc;

use mimic_analysis::{Code, Diagnostic, LineIndex, TimelineEntry};
use mimic_tracks::output::{Format, write_timeline_json, write_timeline_text, write_tracks};
use mimic_tracks::report::error_diagnostic;
use mimic_tracks::{Options, Tracks};

use crate::IdeDiagnostic;
use crate::db::{SourceFile, text_of};
use crate::diagnostics::convert;
use crate::semantics::{ProgramAnalysis, analysis};

/// The analysis of a file without errors, with its program, or its
/// errors.
fn program(
    db: &dyn salsa::Database,
    file: SourceFile,
) -> Result<(Arc<ProgramAnalysis>, Options), Vec<IdeDiagnostic>> {
    let all = crate::diagnostics::diagnostics(db, file);
    let errors: Vec<IdeDiagnostic> = all
        .iter()
        .filter(|d| d.severity == crate::Severity::Error)
        .cloned()
        .collect();
    if !errors.is_empty() {
        return Err(errors);
    }
    let analysis = analysis(db, file);
    match analysis.program() {
        Some(_) => {
            let options = Options::from_config(&analysis.config.config);
            Ok((analysis, options))
        }
        None => Err(no_program(db, file)),
    }
}

/// The error of a file without a program.
fn no_program(db: &dyn salsa::Database, file: SourceFile) -> Vec<IdeDiagnostic> {
    vec![convert(
        db,
        file,
        &Diagnostic::error(
            Code::NoProgram,
            (0, 0),
            "this file has no program to compile",
        ),
    )]
}

/// The tracks of a program.
fn tracks(
    db: &dyn salsa::Database,
    file: SourceFile,
) -> Result<(Arc<ProgramAnalysis>, Tracks), Vec<IdeDiagnostic>> {
    let (analysis, options) = program(db, file)?;
    let Some(program) = analysis.program() else {
        return Err(no_program(db, file));
    };
    match mimic_tracks::compile(program, &options) {
        Ok(tracks) => Ok((analysis, tracks)),
        Err(error) => {
            let placed = analysis
                .source_map
                .place_at(&error_diagnostic(program, &error));
            Err(vec![convert(db, file, &placed)])
        }
    }
}

/// The source lines of the timeline entries of `analysis` (spec 8).
fn entry_lines(
    db: &dyn salsa::Database,
    file: SourceFile,
    analysis: &ProgramAnalysis,
) -> impl Fn(&TimelineEntry) -> (u32, u32) {
    let lines = LineIndex::new(&text_of(db, file));
    let map = analysis.source_map.clone();
    move |entry| map.entry_lines(entry, &lines)
}

/// Bytes written by an output function, as text.
fn written(
    write: impl FnOnce(&mut Vec<u8>) -> std::io::Result<()>,
) -> Result<String, Vec<IdeDiagnostic>> {
    let mut out = Vec::new();
    let result = write(&mut out);
    match result {
        Ok(()) => Ok(String::from_utf8_lossy(&out).into_owned()),
        Err(error) => Err(vec![output_failed(format!(
            "the output could not be written: {error}"
        ))]),
    }
}

/// `mimic compile --format FORMAT`.
pub(crate) fn compile(
    db: &dyn salsa::Database,
    file: SourceFile,
    format: Format,
) -> Result<String, Vec<IdeDiagnostic>> {
    let (_, tracks) = tracks(db, file)?;
    written(|out| write_tracks(&tracks, format, out))
}

/// The animators' formats of `mimic compile` (`mimic-export`).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    /// A Live Link Face CSV take.
    Livelink,
    /// A glTF animation as `.gltf` text.
    Gltf,
    /// A glTF animation as binary `.glb`.
    Glb,
}

/// `mimic compile --format livelink | gltf`: the file's bytes, the
/// animation named `name`.
pub(crate) fn export(
    db: &dyn salsa::Database,
    file: SourceFile,
    format: ExportFormat,
    name: &str,
) -> Result<Vec<u8>, Vec<IdeDiagnostic>> {
    use mimic_export::arkit::ArkitMapping;
    use mimic_export::gltf::{Container, GltfExport, GltfOptions};
    let (_, tracks) = tracks(db, file)?;
    let analysis = analysis(db, file);
    let config = &analysis.config.config;
    let mapping = ArkitMapping::for_config(config);
    let mut out = Vec::new();
    let result = match format {
        ExportFormat::Livelink => mimic_export::livelink::LiveLinkExport::new(
            &tracks,
            Options::from_config(config).rate,
            &mapping,
        )
        .map(|export| export.write(&mut out)),
        ExportFormat::Gltf | ExportFormat::Glb => {
            let options = GltfOptions {
                container: if format == ExportFormat::Glb {
                    Container::Glb
                } else {
                    Container::Gltf
                },
                model: None,
                model_moves: false,
                animation_name: name.to_string(),
            };
            GltfExport::new(&tracks, &mapping, &options).map(|export| export.write(&mut out))
        }
    };
    let message = match result {
        Ok(Ok(())) => return Ok(out),
        Ok(Err(error)) => format!("the output could not be written: {error}"),
        Err(error) => error.message,
    };
    Err(vec![output_failed(message)])
}

/// The error of an output that could not be produced (E0900).
fn output_failed(message: String) -> IdeDiagnostic {
    IdeDiagnostic {
        range: (0, 0),
        severity: crate::Severity::Error,
        code: Code::OutputFailed,
        message,
        help: None,
        related: Vec::new(),
        unnecessary: false,
        fixes: Vec::new(),
    }
}

/// `mimic timeline`, as JSON or as indented text.
pub(crate) fn timeline(
    db: &dyn salsa::Database,
    file: SourceFile,
    json: bool,
) -> Result<String, Vec<IdeDiagnostic>> {
    let (analysis, _) = program(db, file)?;
    let Some(program) = analysis.program() else {
        return Err(no_program(db, file));
    };
    let lines = entry_lines(db, file, &analysis);
    written(|out| {
        if json {
            write_timeline_json(program, &lines, out)
        } else {
            write_timeline_text(program, &lines, out)
        }
    })
}

/// A plot of the tracks as SVG (`mimic plot`).
pub(crate) fn plot_svg(
    db: &dyn salsa::Database,
    file: SourceFile,
) -> Result<String, Vec<IdeDiagnostic>> {
    let (analysis, tracks) = tracks(db, file)?;
    let Some(program) = analysis.program() else {
        return Err(no_program(db, file));
    };
    let lines = entry_lines(db, file, &analysis);
    mimic_tracks::plot::render_svg(program, &tracks, false, &|e| lines(e).0)
        .map_err(|why| vec![output_failed(format!("the plot could not be drawn: {why}"))])
}

#[cfg(test)]
mod tests {
    use mimic_tracks::output::Format;

    use crate::fixture::Fixture;

    #[test]
    fn outputs_of_a_valid_program() {
        let f = Fixture::new(include_str!("../../../examples/paper-table2.mimic"));
        let snap = f.snap();
        let json = snap.compile(f.file, Format::Json).unwrap().unwrap();
        assert!(
            json.starts_with(
                "{\"duration\": 262.0, \"rate\": 60, \"tracks\": {\"eyelid_right\": [["
            )
        );
        let csv = snap.compile(f.file, Format::Csv).unwrap().unwrap();
        assert!(csv.starts_with("parameter,time,value\n"));
        let timeline = snap.timeline(f.file, true).unwrap().unwrap();
        assert!(timeline.contains(
            "\"kind\": \"oscillation\", \"parameter\": \"eyelid_right\", \"line_start\": 3"
        ));
        let text = snap.timeline(f.file, false).unwrap().unwrap();
        assert!(text.starts_with("program: 0 s → 262 s"), "{text}");
        let svg = snap.plot_svg(f.file).unwrap().unwrap();
        assert!(svg.contains("<svg"));
        let ranges = snap.entry_ranges(f.file).unwrap();
        assert_eq!(ranges.len(), 28);
        assert_eq!(
            &f.text[ranges[1].0 as usize..ranges[1].1 as usize][..1],
            "["
        );
    }

    #[test]
    fn errors_instead_of_output() {
        let f = Fixture::new("main { jaw <in=1>; }");
        let errors = f.snap().compile(f.file, Format::Json).unwrap().unwrap_err();
        assert_eq!(errors[0].code, mimic_analysis::Code::FadeWithoutValue);
        assert!(f.snap().timeline(f.file, true).unwrap().is_err());
        assert!(f.snap().plot_svg(f.file).unwrap().is_err());
    }
}
