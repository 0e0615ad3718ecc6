"""The one exception type that reaches the user as a one-line message."""


class MeshtumbleError(Exception):
    """A refusal the user can act on: bad input, an unreadable file, an impossible request.

    The message is one line and names the file (or option) and the problem. The CLI prints it
    as ``meshtumble: error: <message>`` and exits with code 2; no traceback is shown.
    """


class MeshtumbleWarning(UserWarning):
    """Something the user must know about a result that is still given (a stage working on less
    than it should). The CLI prints it as ``meshtumble: warning: <message>`` (once per message),
    whatever filter silences the libraries' own warnings."""
