# Thin shortcuts; every recipe is one cargo command (or .ci/run).

test:
    ./test

ci:
    bash .ci/run

bench:
    cargo bench --workspace

fmt:
    cargo fmt --all

# A long run of the file-mangling property tests (CI runs a bounded number).
fuzz:
    PROPTEST_CASES=20000 cargo test --release --test integration mangled

doc:
    RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps

# Regenerate docs/validation.md from this build (CI fails when it is stale).
validation:
    RAILMODAL_BLESS=1 cargo test --test integration validation

# The source's campaign (fixtures/campaign/README.md): regenerate docs/validation.md
# and print its campaign tables and the source's statements beside the model.
campaign: validation
    sed -n '/^## The source.s campaign/,$p' docs/validation.md
