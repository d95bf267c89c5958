//! Words that name one of a fixed set of values (a contact mode, a stepper,
//! a track input): the one parser the library's enums use for `FromStr`,
//! and the one message when the word names none of them.

/// A word that names none of an enum's values.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{given}` is none of {}", self.choices_text())]
pub struct UnknownChoice {
    /// The word given.
    pub given: String,
    /// The words that would be right, in the enum's order.
    pub choices: Vec<&'static str>,
}

impl UnknownChoice {
    /// The choices as a sentence's end: `"a", "b" or "c"`.
    pub fn choices_text(&self) -> String {
        let quoted: Vec<String> = self.choices.iter().map(|choice| format!("\"{choice}\"")).collect();
        match quoted.split_last() {
            Some((last, [])) => last.clone(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        }
    }
}

/// The value of `all` whose `name` is `text`, exactly.
pub fn parse_choice<T: Copy>(
    text: &str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
) -> Result<T, UnknownChoice> {
    all.iter().copied().find(|&value| name(value) == text).ok_or_else(|| UnknownChoice {
        given: text.to_owned(),
        choices: all.iter().map(|&value| name(value)).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_word_is_found_exactly_or_refused_with_every_choice() {
        let all = [1u8, 2, 3];
        let name = |value: u8| ["one", "two", "three"][usize::from(value) - 1];
        assert_eq!(parse_choice("two", &all, name), Ok(2));
        let refused = parse_choice("Two", &all, name).expect_err("case matters");
        assert_eq!(refused.to_string(), "`Two` is none of \"one\", \"two\" or \"three\"");
        assert_eq!(parse_choice("x", &[1u8], |_| "one").expect_err("none").choices_text(), "\"one\"");
    }
}
