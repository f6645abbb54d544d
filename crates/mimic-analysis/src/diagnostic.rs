//! Diagnostics: every problem has a stable code, a severity, a precise range,
//! a message that says what is wrong and what to do, and related ranges.

/// How serious a diagnostic is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// Stops compilation.
    Error,
    /// Reported; compilation goes on.
    Warning,
}

macro_rules! codes {
    ($($name:ident = $code:literal, $severity:ident, $summary:literal;)*) => {
        /// The stable code of every semantic diagnostic.
        #[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
        pub enum Code { $(#[doc = $summary] $name,)* }

        impl Code {
            /// Every code, in order.
            pub const ALL: &'static [Code] = &[$(Code::$name,)*];

            /// The code as written in messages (`E0101`).
            pub fn as_str(self) -> &'static str {
                match self { $(Code::$name => $code,)* }
            }

            /// The severity of diagnostics with this code.
            pub fn severity(self) -> Severity {
                match self { $(Code::$name => Severity::$severity,)* }
            }

            /// A one-line summary of the problem.
            pub fn summary(self) -> &'static str {
                match self { $(Code::$name => $summary,)* }
            }
        }
    };
}

codes! {
    UnknownName = "E0101", Error, "unknown action name";
    DuplicateDefinition = "E0102", Error, "name defined twice";
    DefinitionShadowsParameter = "E0103", Error, "definition named like a profile parameter";
    RecursiveMacro = "E0104", Error, "recursive macro";
    UnusedDefinition = "W0105", Warning, "definition never used";
    KeyframesOnDefinition = "E0106", Error, "keyframes on a macro or expression";
    UnknownConstant = "E0107", Error, "unknown symbolic constant";
    UnknownParameter = "E0201", Error, "unknown parameter name";
    DuplicateParameter = "E0202", Error, "parameter given twice";
    TwoShapes = "E0203", Error, "two shapes on one action";
    TwoBlendModes = "E0204", Error, "two blending modes on one action";
    NeedsValue = "E0205", Error, "parameter needs a value";
    TakesNoValue = "E0206", Error, "parameter takes no value";
    LeftAndRight = "E0207", Error, "both `left` and `right`";
    RightInSequence = "E0208", Error, "`right` inside a sequence";
    NotAllowedHere = "E0209", Error, "parameter not allowed on this kind of action";
    MixedKinds = "E0210", Error, "fade and oscillation parameters mixed";
    NoKind = "E0211", Error, "atomic action without fade or oscillation parameters";
    FadeWithoutValue = "E0212", Error, "fade without `value`";
    MissingRange = "E0213", Error, "oscillation without `min` and `max`";
    FrequencyCount = "E0214", Error, "oscillation needs exactly one of `freq` and `period`";
    MinAboveMax = "E0215", Error, "`min` greater than `max`";
    NegativeDuration = "E0216", Error, "negative duration";
    NonPositiveFrequency = "E0217", Error, "`freq` or `period` not positive";
    KeyCountMismatch = "E0301", Error, "keyframe times and values differ in number";
    TooFewKeys = "E0302", Error, "fewer than two keyframes";
    NegativeKeyTime = "E0303", Error, "negative keyframe time";
    DecreasingKeyTimes = "E0304", Error, "keyframe times decrease";
    XprUnreadable = "E0400", Error, "expression file cannot be read";
    XprBadLine = "E0401", Error, "malformed line in an expression file";
    XprRepeatedName = "E0402", Error, "parameter set twice in an expression file";
    XprUnknownParameter = "E0403", Error, "expression file names an unknown parameter";
    XprHasErrors = "E0404", Error, "expression file has errors";
    ElasticOutsideParallel = "E0501", Error, "oscillation without `duration` outside a parallel";
    RightOnElastic = "E0502", Error, "`right` on an elastic oscillation";
    ElasticStartsAtEnd = "E0503", Error, "elastic oscillation starts at or after the parallel's end";
    AllElastic = "E0504", Error, "parallel of elastic oscillations only";
    EmptyProgram = "E0505", Error, "program of zero or negative length";
    StartsBeforeZero = "W0506", Warning, "action starts before 0";
    TimeOutOfRange = "E0507", Error, "instant outside the representable range";
    ConnectWithoutNext = "W0508", Warning, "`connect` without a next action";
    ExpansionLimit = "E0509", Error, "macros expand to too many actions";
    NestingLimit = "E0510", Error, "actions nested too deeply";
    TooManySamples = "E0601", Error, "output exceeds the sample limit";
    Clamped = "W0602", Warning, "value clamped to the parameter's range";
    NotFinite = "E0603", Error, "value not a finite number";
    ConfigError = "E0701", Error, "invalid project configuration";
}

/// A range elsewhere that helps explain a diagnostic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Related {
    /// The file, when it is not the diagnostic's own (an expression file).
    pub file: Option<String>,
    /// Byte range.
    pub range: (u32, u32),
    /// What this place is.
    pub message: String,
}

/// One problem found in a program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Stable code such as `E0101` (syntax errors use `E00xx`).
    pub code: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// Byte range in the program (or expression file).
    pub range: (u32, u32),
    /// What is wrong and what to do.
    pub message: String,
    /// Other places that help.
    pub related: Vec<Related>,
    /// A suggestion, shown as `help:`.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic with `code`'s severity.
    pub fn new(code: Code, range: (u32, u32), message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code: code.as_str(),
            severity: code.severity(),
            range,
            message: message.into(),
            related: Vec::new(),
            help: None,
        }
    }

    /// An error diagnostic (the code decides the severity; this reads well
    /// at call sites that report errors).
    pub fn error(code: Code, range: (u32, u32), message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(code, range, message)
    }

    /// Adds a related range in the same file.
    pub fn with_related(mut self, range: (u32, u32), message: impl Into<String>) -> Diagnostic {
        self.related.push(Related {
            file: None,
            range,
            message: message.into(),
        });
        self
    }

    /// Adds a suggestion.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl From<&mimic_syntax::SyntaxError> for Diagnostic {
    fn from(error: &mimic_syntax::SyntaxError) -> Diagnostic {
        Diagnostic {
            code: error.code,
            severity: Severity::Error,
            range: (error.range.start().into(), error.range.end().into()),
            message: error.message.clone(),
            related: Vec::new(),
            help: error.help.clone(),
        }
    }
}
