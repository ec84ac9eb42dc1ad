"""Hooks of the documentation build (mkdocs.yml ``hooks:``).

The docstrings cross-reference in Sphinx's roles (``:func:`hydrocreep.api.judge```), which
mkdocstrings passes to Markdown as they are: the site showed ``:func:`` before each name. Here a
role becomes the code it marks, its last component where Sphinx's ``~`` asks for the short form.
"""

from __future__ import annotations

import re
from typing import Any

#: A Sphinx role as Markdown renders it: ``:func:<code>~a.b</code>``.
ROLE = re.compile(r":(?:py:)?(?:func|meth|class|mod|attr|data|exc|obj|const|term):<code>(~?)([^<]*)</code>")


def without_roles(html: str) -> str:
    """``html`` with each Sphinx role replaced by the code it marks.

    Parameters
    ----------
    html
        a page's HTML

    Returns
    -------
    html : str
        the page's HTML without the roles
    """
    return ROLE.sub(lambda m: f"<code>{m.group(2).rsplit('.', 1)[-1] if m.group(1) else m.group(2)}</code>", html)


def on_page_content(html: str, **kwargs: Any) -> str:
    """mkdocs' hook on each page's HTML.

    Parameters
    ----------
    html
        the page's HTML
    kwargs
        the page, config and files mkdocs passes

    Returns
    -------
    html : str
        the page's HTML without Sphinx roles
    """
    return without_roles(html)
