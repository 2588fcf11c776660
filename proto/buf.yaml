# buf (the test-only tool pinned in tests/js/package.json) reads legd's API
# from here: `buf breaking` compares it with the released API in
# proto/released/ (tests/proto/proto_breaking_test.py, in CI).
version: v2
modules:
  - path: .
breaking:
  use:
    # Wire and source compatibility for generated code in every language:
    # a removed or renumbered field, a changed type, a renamed message.
    - FILE
