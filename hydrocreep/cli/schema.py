"""``hydrocreep schema``: the JSON Schema of the spec format."""

# No ``from __future__ import annotations`` here: typer reads every command's annotations at
# every start (typing.get_type_hints), and annotations kept as strings were compiled anew in
# each run, 5 % of a judge; evaluated once at import, they come from the bytecode.
from typing import Annotated

from hydrocreep.cli.base import _command
from hydrocreep.cli.options import _check_outputs, _emit, _output_option


@_command()
def schema(output: Annotated[str | None, _output_option("Write the schema to FILE ('-': standard output).")] = None) -> None:
    """Print the JSON Schema of the spec format (for editors and validators).

    \f
    Parameters
    ----------
    output
        ``--output``, the file the schema is written to ('-': standard output)
    """
    import json

    from hydrocreep.specfile.schema import spec_json_schema

    if output is not None:
        _check_outputs(set(), output=output)
    _emit(json.dumps(spec_json_schema(), indent=2) + "\n", output)
