//! Whether what agimus prints on stderr uses colour, chosen once at start-up: `--color
//! always|never`, or under `auto` (the default) colour when stderr is a terminal and
//! `NO_COLOR` is unset or empty (the no-color.org convention). Only diagnostics are
//! coloured; progress bars are not.

use std::io::IsTerminal;
use std::sync::OnceLock;

use crate::cli::ColorChoice;

static CHOICE: OnceLock<ColorChoice> = OnceLock::new();

/// How diagnostics are drawn on stderr.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// The graphical form (source snippets, Unicode frames), in colour or not.
    Graphical {
        /// ANSI colours.
        colour: bool,
    },
    /// One plain line per diagnostic (stderr is not a terminal, colour not asked for).
    Plain,
}

/// Records the command line's choice (the first call wins).
pub fn set(choice: ColorChoice) {
    let _ = CHOICE.set(choice);
}

/// The style of diagnostics on stderr.
pub fn stderr_style() -> Style {
    let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
    style(
        CHOICE.get().copied().unwrap_or_default(),
        std::io::stderr().is_terminal(),
        no_color,
    )
}

fn style(choice: ColorChoice, terminal: bool, no_color: bool) -> Style {
    match choice {
        ColorChoice::Always => Style::Graphical { colour: true },
        ColorChoice::Never if terminal => Style::Graphical { colour: false },
        ColorChoice::Auto if terminal => Style::Graphical { colour: !no_color },
        ColorChoice::Never | ColorChoice::Auto => Style::Plain,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_color_turns_colour_off_under_auto_only() {
        let graphical = |colour| Style::Graphical { colour };
        assert_eq!(style(ColorChoice::Auto, true, false), graphical(true));
        assert_eq!(style(ColorChoice::Auto, true, true), graphical(false));
        assert_eq!(style(ColorChoice::Auto, false, false), Style::Plain);
        assert_eq!(style(ColorChoice::Always, false, true), graphical(true));
        assert_eq!(style(ColorChoice::Never, true, false), graphical(false));
        assert_eq!(style(ColorChoice::Never, false, false), Style::Plain);
    }
}
