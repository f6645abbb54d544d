//! Conversions of signature help, document links, workspace symbols and
//! the documentation links of diagnostic codes.

use mimic_ide::{Code, DocumentSymbol};
use tower_lsp_server::ls_types::{self as lsp, Uri};

use super::{Encoding, range};
use mimic_ide::LineIndex;

/// Signature help; parameter labels as offsets in UTF-16 units of the label.
pub fn signature_help(h: &mimic_ide::SignatureHelp) -> lsp::SignatureHelp {
    let units = |byte: u32| -> u32 {
        let byte = (byte as usize).min(h.label.len());
        let prefix = h.label.get(..byte).unwrap_or(&h.label);
        prefix.encode_utf16().count() as u32
    };
    let markdown = |value: &str| {
        lsp::Documentation::MarkupContent(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value: value.to_owned(),
        })
    };
    let parameters = h
        .parameters
        .iter()
        .map(|p| lsp::ParameterInformation {
            label: lsp::ParameterLabel::LabelOffsets([units(p.label.0), units(p.label.1)]),
            documentation: Some(markdown(&p.documentation)),
        })
        .collect();
    lsp::SignatureHelp {
        signatures: vec![lsp::SignatureInformation {
            label: h.label.clone(),
            documentation: Some(markdown(&h.documentation)),
            parameters: Some(parameters),
            active_parameter: h.active.map(|a| a as u32),
        }],
        active_signature: Some(0),
        active_parameter: h.active.map(|a| a as u32),
    }
}

/// A link to the file a `defxpr` names (`None` if its path makes no URI).
pub fn document_link(
    index: &LineIndex,
    l: &mimic_ide::DocumentLink,
    enc: Encoding,
) -> Option<lsp::DocumentLink> {
    Some(lsp::DocumentLink {
        range: range(index, l.range, enc),
        target: Some(Uri::from_file_path(&l.target)?),
        tooltip: Some(l.target.display().to_string()),
        data: None,
    })
}

/// A workspace symbol at `location`.
pub fn workspace_symbol(
    s: &DocumentSymbol,
    location: lsp::Location,
    container: Option<String>,
) -> lsp::WorkspaceSymbol {
    lsp::WorkspaceSymbol {
        name: s.name.clone(),
        kind: super::symbol_kind(s.kind),
        tags: None,
        container_name: container,
        location: lsp::OneOf::Left(location),
        data: None,
    }
}

/// The `codeDescription` of a diagnostic with `code`, under the setting
/// `docsUrl` (`None` without it, or when the address is no URI).
pub fn code_description(base: Option<&str>, code: &str) -> Option<lsp::CodeDescription> {
    let code = *Code::ALL.iter().find(|c| c.as_str() == code)?;
    let href = mimic_ide::code_url(base?, code)?.parse::<Uri>().ok()?;
    Some(lsp::CodeDescription { href })
}

/// Sets the `codeDescription` of every diagnostic from its code.
pub fn describe_codes(diagnostics: &mut [lsp::Diagnostic], base: Option<&str>) {
    for d in diagnostics {
        if let Some(lsp::NumberOrString::String(code)) = &d.code {
            d.code_description = code_description(base, code);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn code_descriptions() {
        let d = code_description(Some("https://example.org/codes/"), "E0101");
        assert_eq!(
            d.map(|d| d.href.as_str().to_owned()).as_deref(),
            Some("https://example.org/codes/E0101")
        );
        assert!(code_description(None, "E0101").is_none());
        assert!(code_description(Some("https://example.org/"), "X9999").is_none());
    }
}
