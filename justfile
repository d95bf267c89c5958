# Thin shortcuts; every recipe is one cargo command (or .ci/run).

test:
    ./test

ci:
    bash .ci/run

bench:
    cargo bench --workspace

fmt:
    cargo fmt --all

# Long runs of the property tests against hostile input (CI runs a bounded number):
# mangled model and scenario files; outputs onto links, loops, devices and
# directories; names and file names holding control characters.
fuzz:
    PROPTEST_CASES=20000 cargo test --release --test integration mangled
    PROPTEST_CASES=2000 cargo test --release --test integration hostile

doc:
    RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps

# Regenerate docs/validation.md from this build (CI fails when it is stale).
validation:
    RAILMODAL_BLESS=1 cargo test --test integration validation

# The source's campaign (fixtures/campaign/README.md): regenerate docs/validation.md
# and print its campaign tables and the source's statements beside the model.
campaign: validation
    sed -n '/^## The source.s campaign/,$p' docs/validation.md
