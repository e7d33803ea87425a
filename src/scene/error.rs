//! The one error of the scene layer: a value or a file that cannot be used,
//! naming the field at fault; and how a value is quoted in a message.

use std::fmt;

/// A scene that cannot be used, with the field at fault.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// Dotted path of the offending field (empty when the file does not parse at all).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

impl std::error::Error for SceneError {}

/// The error `message` about `field`.
pub fn error(field: impl Into<String>, message: impl Into<String>) -> SceneError {
    SceneError {
        field: field.into(),
        message: message.into(),
    }
}

/// A value quoted in a message: in full up to 60 characters, else its
/// start and its length.
pub fn quoted(text: &str) -> String {
    const SHOWN: usize = 60;
    let count = text.chars().count();
    if count <= SHOWN {
        text.to_string()
    } else {
        let start: String = text.chars().take(SHOWN - 20).collect();
        format!("{start}… ({count} characters)")
    }
}
