# Sourced by the scripts that walk every packaged vehicle × testcase.
# `packaged_names BIN KIND`: the names `BIN list-examples` lists under
# "Packaged KIND:" (vehicles or testcases), one per line — the indented
# lines of that section.
packaged_names() { "$1" list-examples | awk -v want="$2:" '/^Packaged /{s=$2} /^  / && s==want {print $1}'; }
