//! The typed AST: thin wrappers over [`SyntaxNode`]s, rust-analyzer style.
//!
//! Every accessor returns `Option` (or an empty iterator): after a syntax
//! error any part of a node may be missing.

use crate::SyntaxKind::{self, *};
use crate::{SyntaxNode, SyntaxToken};

/// A typed view of a syntax node of some kind(s).
pub trait AstNode {
    /// True if nodes of `kind` can be viewed as `Self`.
    fn can_cast(kind: SyntaxKind) -> bool
    where
        Self: Sized;
    /// Views `node` as `Self` if it is of the right kind.
    fn cast(node: SyntaxNode) -> Option<Self>
    where
        Self: Sized;
    /// The underlying node.
    fn syntax(&self) -> &SyntaxNode;
}

macro_rules! ast_node {
    ($(#[doc = $doc:literal])* $name:ident = $kind:ident) => {
        $(#[doc = $doc])*
        #[derive(Clone, PartialEq, Eq, Hash, Debug)]
        pub struct $name(SyntaxNode);

        impl AstNode for $name {
            fn can_cast(kind: SyntaxKind) -> bool {
                kind == $kind
            }
            fn cast(node: SyntaxNode) -> Option<Self> {
                (node.kind() == $kind).then(|| $name(node))
            }
            fn syntax(&self) -> &SyntaxNode {
                &self.0
            }
        }
    };
}

ast_node!(/// The whole file.
    SourceFile = SOURCE_FILE);
ast_node!(/// `def NAME group`.
    MacroDef = MACRO_DEF);
ast_node!(/// `defxpr NAME "file.xpr";`.
    XprDef = XPR_DEF);
ast_node!(/// `main <params> group`.
    Main = MAIN);
ast_node!(/// `{ action... }`: actions one after the other.
    Sequence = SEQUENCE);
ast_node!(/// `[ action... ]`: actions at the same time.
    Parallel = PARALLEL);
ast_node!(/// `NAME <params> ( times ; values ; )`.
    KeyframeAction = KEYFRAME_ACTION);
ast_node!(/// `NAME <params> ;`: a generated action, a macro use or an expression use.
    NamedAction = NAMED_ACTION);
ast_node!(/// `<params> group`: a nested group.
    GroupAction = GROUP_ACTION);
ast_node!(/// `< param, ... >`.
    ParamList = PARAM_LIST);
ast_node!(/// `name` or `name = value` inside `< >`.
    Param = PARAM);
ast_node!(/// `( times ; values ; )`.
    Keyframes = KEYFRAMES);

/// The first direct child token of `kind`.
fn token(node: &SyntaxNode, kind: SyntaxKind) -> Option<SyntaxToken> {
    node.children_with_tokens()
        .filter_map(|it| it.into_token())
        .find(|t| t.kind() == kind)
}

/// The first direct child node that casts to `N`.
fn child<N: AstNode>(node: &SyntaxNode) -> Option<N> {
    node.children().find_map(N::cast)
}

/// The NUMBER tokens directly in the first child node of `kind`.
fn numbers_in(node: &SyntaxNode, kind: SyntaxKind) -> Vec<SyntaxToken> {
    node.children()
        .find(|n| n.kind() == kind)
        .map(|section| {
            section
                .children_with_tokens()
                .filter_map(|it| it.into_token())
                .filter(|t| t.kind() == NUMBER)
                .collect()
        })
        .unwrap_or_default()
}

/// A top-level item.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Item {
    /// `def`.
    MacroDef(MacroDef),
    /// `defxpr`.
    XprDef(XprDef),
    /// `main`.
    Main(Main),
}

/// A definition: a macro or an expression file.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Definition {
    /// `def NAME group`.
    Macro(MacroDef),
    /// `defxpr NAME "file"`.
    Xpr(XprDef),
}

impl AstNode for Item {
    fn can_cast(kind: SyntaxKind) -> bool {
        matches!(kind, MACRO_DEF | XPR_DEF | MAIN)
    }
    fn cast(node: SyntaxNode) -> Option<Self> {
        Some(match node.kind() {
            MACRO_DEF => Item::MacroDef(MacroDef(node)),
            XPR_DEF => Item::XprDef(XprDef(node)),
            MAIN => Item::Main(Main(node)),
            _ => return None,
        })
    }
    fn syntax(&self) -> &SyntaxNode {
        match self {
            Item::MacroDef(it) => it.syntax(),
            Item::XprDef(it) => it.syntax(),
            Item::Main(it) => it.syntax(),
        }
    }
}

impl AstNode for Definition {
    fn can_cast(kind: SyntaxKind) -> bool {
        matches!(kind, MACRO_DEF | XPR_DEF)
    }
    fn cast(node: SyntaxNode) -> Option<Self> {
        Some(match node.kind() {
            MACRO_DEF => Definition::Macro(MacroDef(node)),
            XPR_DEF => Definition::Xpr(XprDef(node)),
            _ => return None,
        })
    }
    fn syntax(&self) -> &SyntaxNode {
        match self {
            Definition::Macro(it) => it.syntax(),
            Definition::Xpr(it) => it.syntax(),
        }
    }
}

impl Definition {
    /// The defined name.
    pub fn name(&self) -> Option<SyntaxToken> {
        match self {
            Definition::Macro(it) => it.name(),
            Definition::Xpr(it) => it.name(),
        }
    }
}

impl SourceFile {
    /// Definitions and `main`s in source order.
    pub fn items(&self) -> impl Iterator<Item = Item> + use<> {
        self.0.children().filter_map(Item::cast)
    }

    /// The definitions in source order (including any after `main`).
    pub fn definitions(&self) -> impl Iterator<Item = Definition> + use<> {
        self.0.children().filter_map(Definition::cast)
    }

    /// The first `main`.
    pub fn main(&self) -> Option<Main> {
        child(&self.0)
    }
}

impl MacroDef {
    /// The keyword `def`.
    pub fn def_kw(&self) -> Option<SyntaxToken> {
        token(&self.0, DEF_KW)
    }
    /// The macro's name.
    pub fn name(&self) -> Option<SyntaxToken> {
        token(&self.0, IDENT)
    }
    /// The macro's body.
    pub fn group(&self) -> Option<Group> {
        child(&self.0)
    }
}

impl XprDef {
    /// The keyword `defxpr`.
    pub fn defxpr_kw(&self) -> Option<SyntaxToken> {
        token(&self.0, DEFXPR_KW)
    }
    /// The expression's name.
    pub fn name(&self) -> Option<SyntaxToken> {
        token(&self.0, IDENT)
    }
    /// The STRING token of the file name, quotes included.
    pub fn file(&self) -> Option<SyntaxToken> {
        token(&self.0, STRING)
    }
    /// The file name with the quotes removed and `\"`, `\\` unescaped
    /// (best effort for an unterminated or badly escaped string).
    pub fn path(&self) -> Option<String> {
        self.file().map(|t| unescape_string(t.text()))
    }
    /// The ERROR node of an unquoted file name (`defxpr x smile.xpr`), for a quick fix.
    pub fn bare_file_name(&self) -> Option<SyntaxNode> {
        self.0.children().find(|n| n.kind() == ERROR)
    }
}

/// The contents of a STRING token's text: quotes removed, `\"` and `\\` unescaped.
/// Any other backslash is kept as written.
pub fn unescape_string(text: &str) -> String {
    let inner = text.strip_prefix('"').unwrap_or(text);
    let inner = if inner.ends_with('"') && !ends_with_escaped_quote(inner) {
        &inner[..inner.len() - 1]
    } else {
        inner
    };
    let mut out = String::with_capacity(inner.len());
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            match chars.next() {
                Some(e @ ('"' | '\\')) => out.push(e),
                Some(other) => {
                    out.push('\\');
                    out.push(other);
                }
                None => out.push('\\'),
            }
        } else {
            out.push(c);
        }
    }
    out
}

/// True if the final `"` of `s` is escaped by an odd number of backslashes.
fn ends_with_escaped_quote(s: &str) -> bool {
    let before = &s.as_bytes()[..s.len() - 1];
    before.iter().rev().take_while(|&&b| b == b'\\').count() % 2 == 1
}

impl Main {
    /// The keyword `main` (missing after the error "expected `main`").
    pub fn main_kw(&self) -> Option<SyntaxToken> {
        token(&self.0, MAIN_KW)
    }
    /// `main`'s parameters.
    pub fn params(&self) -> Option<ParamList> {
        child(&self.0)
    }
    /// The program's group.
    pub fn group(&self) -> Option<Group> {
        child(&self.0)
    }
}

/// A sequence or a parallel.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Group {
    /// `{ ... }`.
    Sequence(Sequence),
    /// `[ ... ]`.
    Parallel(Parallel),
}

impl AstNode for Group {
    fn can_cast(kind: SyntaxKind) -> bool {
        matches!(kind, SEQUENCE | PARALLEL)
    }
    fn cast(node: SyntaxNode) -> Option<Self> {
        Some(match node.kind() {
            SEQUENCE => Group::Sequence(Sequence(node)),
            PARALLEL => Group::Parallel(Parallel(node)),
            _ => return None,
        })
    }
    fn syntax(&self) -> &SyntaxNode {
        match self {
            Group::Sequence(it) => it.syntax(),
            Group::Parallel(it) => it.syntax(),
        }
    }
}

impl Group {
    /// The actions in source order.
    pub fn actions(&self) -> impl Iterator<Item = Action> + use<> {
        self.syntax().children().filter_map(Action::cast)
    }
    /// The underlying node.
    pub fn syntax(&self) -> &SyntaxNode {
        AstNode::syntax(self)
    }
    /// True for `{ }`, false for `[ ]`.
    pub fn is_sequence(&self) -> bool {
        matches!(self, Group::Sequence(_))
    }
    /// The opening `{` or `[`.
    pub fn l_token(&self) -> Option<SyntaxToken> {
        let kind = if self.is_sequence() { L_BRACE } else { L_BRACK };
        token(self.syntax(), kind)
    }
    /// The closing `}` or `]` (missing after an error).
    pub fn r_token(&self) -> Option<SyntaxToken> {
        let kind = if self.is_sequence() { R_BRACE } else { R_BRACK };
        token(self.syntax(), kind)
    }
}

/// One action of a group.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Action {
    /// `NAME <params> ( ... )`.
    Keyframe(KeyframeAction),
    /// `NAME <params> ;`.
    Named(NamedAction),
    /// `<params> group`.
    Group(GroupAction),
}

impl AstNode for Action {
    fn can_cast(kind: SyntaxKind) -> bool {
        matches!(kind, KEYFRAME_ACTION | NAMED_ACTION | GROUP_ACTION)
    }
    fn cast(node: SyntaxNode) -> Option<Self> {
        Some(match node.kind() {
            KEYFRAME_ACTION => Action::Keyframe(KeyframeAction(node)),
            NAMED_ACTION => Action::Named(NamedAction(node)),
            GROUP_ACTION => Action::Group(GroupAction(node)),
            _ => return None,
        })
    }
    fn syntax(&self) -> &SyntaxNode {
        match self {
            Action::Keyframe(it) => it.syntax(),
            Action::Named(it) => it.syntax(),
            Action::Group(it) => it.syntax(),
        }
    }
}

impl Action {
    /// The action's parameters.
    pub fn params(&self) -> Option<ParamList> {
        child(self.syntax())
    }
    /// The underlying node.
    pub fn syntax(&self) -> &SyntaxNode {
        AstNode::syntax(self)
    }
    /// The name of a keyframe or named action (`None` for a group).
    pub fn name(&self) -> Option<SyntaxToken> {
        match self {
            Action::Keyframe(it) => it.name(),
            Action::Named(it) => it.name(),
            Action::Group(_) => None,
        }
    }
}

impl KeyframeAction {
    /// The animation parameter.
    pub fn name(&self) -> Option<SyntaxToken> {
        token(&self.0, IDENT)
    }
    /// The action's parameters.
    pub fn params(&self) -> Option<ParamList> {
        child(&self.0)
    }
    /// `( times ; values ; )`.
    pub fn keyframes(&self) -> Option<Keyframes> {
        child(&self.0)
    }
}

impl Keyframes {
    /// The NUMBER tokens of the times (before the first `;`).
    pub fn times(&self) -> Vec<SyntaxToken> {
        numbers_in(&self.0, KEY_TIMES)
    }
    /// The NUMBER tokens of the values (between the first and the second `;`).
    pub fn values(&self) -> Vec<SyntaxToken> {
        numbers_in(&self.0, KEY_VALUES)
    }
}

impl NamedAction {
    /// The name: an animation parameter, a macro or an expression.
    pub fn name(&self) -> Option<SyntaxToken> {
        token(&self.0, IDENT)
    }
    /// The action's parameters.
    pub fn params(&self) -> Option<ParamList> {
        child(&self.0)
    }
}

impl GroupAction {
    /// The group's parameters.
    pub fn params(&self) -> Option<ParamList> {
        child(&self.0)
    }
    /// The nested group.
    pub fn group(&self) -> Option<Group> {
        child(&self.0)
    }
}

impl ParamList {
    /// The parameters in source order.
    pub fn params(&self) -> impl Iterator<Item = Param> + use<> {
        self.0.children().filter_map(Param::cast)
    }
}

/// The value of a parameter: `value=0.5` or `value=NAME`.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum ParamValue {
    /// A NUMBER token.
    Number(SyntaxToken),
    /// An IDENT token naming a constant.
    Name(SyntaxToken),
}

impl ParamValue {
    /// The value's token.
    pub fn token(&self) -> &SyntaxToken {
        match self {
            ParamValue::Number(t) | ParamValue::Name(t) => t,
        }
    }
}

/// A token of a parameter, read from the green tree without allocating.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamToken {
    /// `IDENT` or `NUMBER`.
    pub kind: SyntaxKind,
    /// The token itself (shared, not copied).
    pub green: rowan::GreenToken,
    /// Where it stands in the file.
    pub range: rowan::TextRange,
}

impl ParamToken {
    /// The token's text.
    pub fn text(&self) -> &str {
        self.green.text()
    }
}

/// The pieces of one parameter, read in a single pass over its tokens.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamParts {
    /// The parameter's name (before `=`).
    pub name: Option<ParamToken>,
    /// The range of the `=` token.
    pub eq: Option<rowan::TextRange>,
    /// The value after `=`: a `NUMBER` or an `IDENT` (a constant).
    pub value: Option<ParamToken>,
    /// The parameter's text range.
    pub range: rowan::TextRange,
}

impl ParamList {
    /// Every parameter's name, `=` and value, read straight from the green
    /// tree: what [`Param::name`], [`Param::eq_token`] and [`Param::value`]
    /// give one by one, without allocating a cursor per token.
    pub fn parts(&self) -> Vec<ParamParts> {
        let mut out = Vec::new();
        let mut offset = self.0.text_range().start();
        for child in self.0.green().children() {
            let len = child.text_len();
            if let rowan::NodeOrToken::Node(node) = child
                && SyntaxKind::from_raw(node.kind().0) == Some(PARAM)
            {
                out.push(param_parts(node, offset));
            }
            offset += len;
        }
        out
    }
}

fn param_parts(node: &rowan::GreenNodeData, start: rowan::TextSize) -> ParamParts {
    let mut parts = ParamParts {
        name: None,
        eq: None,
        value: None,
        range: rowan::TextRange::at(start, node.text_len()),
    };
    let mut offset = start;
    for child in node.children() {
        let len = child.text_len();
        let range = rowan::TextRange::at(offset, len);
        offset += len;
        let rowan::NodeOrToken::Token(token) = child else {
            continue;
        };
        let Some(kind) = SyntaxKind::from_raw(token.kind().0) else {
            continue;
        };
        if kind.is_trivia() || kind == ERROR_TOKEN {
            continue;
        }
        let param_token = || ParamToken {
            kind,
            green: token.to_owned(),
            range,
        };
        match (parts.eq, kind) {
            (None, EQ) => parts.eq = Some(range),
            (None, IDENT) if parts.name.is_none() => parts.name = Some(param_token()),
            (Some(_), NUMBER | IDENT) if parts.value.is_none() => parts.value = Some(param_token()),
            (Some(_), _) if parts.value.is_none() => break,
            _ => {}
        }
    }
    parts
}

impl Param {
    /// The parameter's name (before `=`).
    pub fn name(&self) -> Option<SyntaxToken> {
        self.0
            .children_with_tokens()
            .filter_map(|it| it.into_token())
            .take_while(|t| t.kind() != EQ)
            .find(|t| t.kind() == IDENT)
    }
    /// The `=` token.
    pub fn eq_token(&self) -> Option<SyntaxToken> {
        token(&self.0, EQ)
    }
    /// The value after `=`.
    pub fn value(&self) -> Option<ParamValue> {
        let token = self
            .0
            .children_with_tokens()
            .filter_map(|it| it.into_token())
            .skip_while(|t| t.kind() != EQ)
            .skip(1)
            .find(|t| !t.kind().is_trivia() && t.kind() != ERROR_TOKEN)?;
        match token.kind() {
            NUMBER => Some(ParamValue::Number(token)),
            IDENT => Some(ParamValue::Name(token)),
            _ => None,
        }
    }
}
