//! The warnings and errors of producing a program's tracks, for its
//! diagnostics: the query over [`mimic_tracks::bound::check_program`],
//! which compiles only the parameters whose blended value may leave their
//! range. It reads the position-free program, so an edit that moves text
//! only does not re-run it.

use std::sync::Arc;

use mimic_tracks::Options;
use mimic_tracks::report::TrackDiagnostic;

use crate::db::{SourceFile, project_config};
use crate::semantics::{has_errors, resolved};

/// The diagnostics of producing the tracks of a program without errors.
#[salsa::tracked(returns(clone))]
pub(crate) fn track_check(db: &dyn salsa::Database, file: SourceFile) -> Arc<Vec<TrackDiagnostic>> {
    if has_errors(db, file) {
        return Arc::new(Vec::new());
    }
    let timed = resolved(db, file);
    let Some(program) = &timed.program else {
        return Arc::new(Vec::new());
    };
    let options = Options::from_config(&project_config(db, file).config);
    Arc::new(mimic_tracks::bound::check_program(
        program,
        &timed.by_parameter,
        &options,
    ))
}
