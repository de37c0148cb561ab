# Checks before each commit (pre-commit install; pre-commit from Debian or pip). The hooks are
# local: they run the tools on the path and in viewer/node_modules, nothing is fetched. make test
# runs the same checks (format_check, python_lint, viewer_lint, theory_refs) except ruff, which
# is not packaged for Debian 12: install it (pip install ruff) to run it here.
repos:
  - repo: local
    hooks:
      - id: clang-format
        name: clang-format (the repository's .clang-format)
        language: system
        entry: clang-format --dry-run --Werror
        types_or: [c++]
      - id: ruff
        name: ruff check (Python; ruff.toml)
        language: system
        entry: ruff check --force-exclude
        types: [python]
      - id: pyflakes
        name: pyflakes (Python)
        language: system
        entry: python3 -m pyflakes
        types: [python]
      - id: eslint
        name: eslint (viewer/eslint.config.mjs)
        language: system
        entry: bash -c 'cd viewer && node_modules/.bin/eslint --max-warnings 0 .'
        files: ^viewer/(src/|[^/]*\.m?js$)
        pass_filenames: false
      - id: theory-refs
        name: every (T n) cited is defined in docs/theory.md
        language: system
        entry: python3 scripts/check_theory_refs.py
        pass_filenames: false
        always_run: true
