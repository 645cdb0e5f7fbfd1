//! The compiler's registries of diagnostic codes and their long
//! explanations (`faber explain`): [`LANGUAGE`] (`E00xx`–`E07xx`, `W00xx`)
//! and [`PDDL`] (`E08xx`, `W08xx`: PDDL import and plan files).
//!
//! Ranges: `E00xx` syntax, `E01xx` modules and names, `E02xx` sorts,
//! `E03xx` predicates and clauses, `E04xx` spatial definitions, `E05xx`
//! tools and scenes, `E06xx` actions and problems, `E07xx` learning and
//! hypotheses, `E08xx` PDDL import and plan validation, `E09xx` the engine's
//! runtime errors (`faber_logic::codes`); `W…` warnings.
//!
//! Every crate that reports codes keeps its table(s) here, in this one
//! format ([`CodeInfo`]); `faber explain` chains them (the one place that
//! sees them all). Each explanation is plain text for a terminal: what is
//! wrong and why, an erroneous example, the corrected example (both
//! indented four spaces: see [`examples`]), and related codes.
//! [`format_problems`] states the rules of the format; each registry has
//! one test that checks them and runs every example: the erroneous one
//! must report its code and the corrected one must be clean. The language's
//! examples are faber (or, for `E0005`, Prolog) source; the PDDL examples
//! are a domain, optionally a problem and plan lines ([`pddl_example`]).

pub use crate::diag::CodeInfo;

/// All codes of the language (sorted by code).
pub const LANGUAGE: &[CodeInfo] = &[
    CodeInfo {
        code: "E0001",
        title: "syntax error",
        explanation: r#"The text cannot be read as faber: at the marked place the parser
expected something else, and the message lists what it would have
accepted. After a syntax error the parser skips to the next line that
starts an item in the first column and goes on, so one run can report
several; later errors are sometimes caused by the first.

Erroneous example:

    sort side = left | right
    derived facing(s: side);

The sort declaration is missing its final `;`, so `derived` is read where
`;` or `|` was expected. Where the parser stops at the first word of a
line and a `.` or `;` would have done, the error is said at the end of the
line before ("missing `;` after this item?"), with the place the parser
stopped as a second label.

Corrected example:

    sort side = left | right;
    derived facing(s: side);

Every item ends with `;`, a `}` block, or (for clauses) `.`."#,
    },
    CodeInfo {
        code: "E0002",
        title: "a field is given twice",
        explanation: r#"A field of an action (`pre:`, `add:`, `del:`, `does:`) or of a demo
(`scene`, `action`, `state`) appears more than once. faber does not merge
the two, because a second `pre:` is usually a copy-and-paste slip and
silently joining them could hide it.

Erroneous example:

    sort block <: object;
    fluent clear(x: block);
    fluent holding(x: block);
    action grab(x: block) {
        add: holding(x);
        add: clear(x);
    }

Corrected example:

    sort block <: object;
    fluent clear(x: block);
    fluent holding(x: block);
    action grab(x: block) {
        add: holding(x), clear(x);
    }"#,
    },
    CodeInfo {
        code: "E0003",
        title: "a number cannot be represented",
        explanation: r#"A number literal is out of range: an integer in a clause or term
must fit in a signed 64-bit integer (from -9223372036854775808 to
9223372036854775807), and a decimal number must be a valid floating-point
value. faber reports it rather than wrapping or rounding it silently.

Erroneous example:

    limit(99999999999999999999).

Corrected example:

    limit(9223372036854775807).

For a large magnitude that need not be exact, write a float instead, e.g.
`limit(1.0e20).`."#,
    },
    CodeInfo {
        code: "E0004",
        title: "unknown escape sequence",
        explanation: r#"A string ("…") or a quoted atom ('…') contains a backslash followed by
a character that is not an escape. The escapes are those of ISO and
SWI-Prolog: \n \t \r \a \b \f \v \0 \e \s, and \\ \' \" \` for the
characters themselves; a backslash at the end of a line continues the
text on the next line.

Erroneous example:

    path("C:\data").

`\d` is not an escape.

Corrected example:

    path("C:\\data").

Write `\\` for a literal backslash."#,
    },
    CodeInfo {
        code: "E0005",
        title: "faber declarations in a Prolog file",
        explanation: r#"A plain Prolog file (`.pl`, read by `faber query` and the engine's
Prolog reader) holds only clauses and directives. It was found to contain
a faber item (`sort`, `derived`, `action`, `scene`, …), which only a
`.fab` file may hold: a `.pl` file is not checked, so its declarations
would have no meaning.

Erroneous example (in `colours.pl`):

    sort colour = red | green;
    colour_of(grass, green).

Corrected example:

    colour(red).
    colour(green).
    colour_of(grass, green).

Or rename the file to `colours.fab` to use faber's declarations."#,
    },
    CodeInfo {
        code: "E0006",
        title: "source file is not valid UTF-8",
        explanation: r#"faber reads source files (`.fab`, `.pl`, `.pddl`) as UTF-8. This file
holds a byte that cannot start or continue a UTF-8 character, usually
because an editor saved it in another encoding (Latin-1, Windows-1252).
The message gives the offset and the line of the first bad byte; the
line is shown with that byte replaced by `�`.

Erroneous example (`\xE9` stands for the one byte 0xE9, Latin-1's `é`):

    % caf\xE9 and tea
    sort drink = coffee | tea;

Corrected example:

    % café and tea
    sort drink = coffee | tea;

Save the file as UTF-8; `iconv -f latin1 -t utf-8` converts one."#,
    },
    CodeInfo {
        code: "E0009",
        title: "nesting too deep",
        explanation: r#"A term or expression nests deeper than the reader accepts: 500
levels. Each pair of brackets counts, as does each compound and each
prefix operator (`- - - 1`). Chains of infix operators (`1 + 1 + … + 1`,
`a ; b ; …`, a clause body's goals) and the elements of a list do not
count: they may be of any length. The error points where the nesting
passes the limit; that item is left out and the rest of the file is
checked.

Erroneous example (`[…]` stands for 501 nested pairs of brackets):

    derived deep(x: object);
    deep(X) :- X = […].

Corrected example:

    derived deep(x: object);
    deep(X) :- X = [[[a]]].

For a longer list or a deeper term, build it when the program runs (e.g.
with `numlist/3` or a recursive predicate): the engine has no such
limit."#,
    },
    CodeInfo {
        code: "E0010",
        title: "too many errors in one file",
        explanation: r#"faber reports at most 100 errors for each file. The errors after the
hundredth are not shown: this one error says how many there are and
where the first of them is. A file with so many errors is often not a
faber file at all (a binary or encoded file, or the wrong path).

Erroneous example (`…` stands for 100 more lines like the first):

    sort 1;
    …

Corrected example:

    sort one;

Fix the errors shown (or check the right file) and check again: the
ones not shown then come into view."#,
    },
    CodeInfo {
        code: "E0101",
        title: "unknown module",
        explanation: r#"A `use` names a module that does not exist. `use std::NAME;` loads a
module of faber's standard library, which has `std::geometry` (extents,
sides, ends and the spatial relations), `std::tools` (the structural
predicates of tools), `std::gripper` (the standard gripper actions),
`std::fit` (how a part sits on an object: `aligned`) and `std::reach`
(whether a tool reaches out of a container: `reaches_out`). Any other
path with `::` is an error; a file is used by its path in quotes,
`use "file.fab";`.

Erroneous example:

    use std::geometri;

Corrected example:

    use std::geometry;

See also E0102 (a file named in `use` cannot be loaded)."#,
    },
    CodeInfo {
        code: "E0102",
        title: "cannot load a used file",
        explanation: r#"A `use "path";` names a file that cannot be read: it does not exist,
or it cannot be opened. The path is relative to the directory of the file
that contains the `use`, not to the current directory; the message gives
the full path that was tried and the reason.

Erroneous example (in `domains/shop/shop.fab`):

    use "shapes.fab";

The file is `domains/shop/lib/shapes.fab`, so this looks for
`domains/shop/shapes.fab`.

Corrected example:

    use "lib/shapes.fab";

See also E0101 (an unknown `std::` module)."#,
    },
    CodeInfo {
        code: "E0103",
        title: "a name is defined twice",
        explanation: r#"The same name is defined twice where names must be unique. This covers
sorts (including the built-in ones such as `object` and `number`),
predicates with the same name and arity, objects (also tools and their
parts, whose objects are named `TOOL_PART`, and names that are already
values of an enumerated sort), behaviours, actions, scenes, states, demos,
problems, the parameters of one action and the parts of one tool. The
vocabulary of all modules is one namespace, so a clash may be with a
`use`d module; a file's own world item shadows one that a `use` imports.

Erroneous example:

    sort block <: object;
    object a, b: block;
    object a: block;

Corrected example:

    sort block <: object;
    object a, b: block;

The second label of the diagnostic points at the first definition."#,
    },
    CodeInfo {
        code: "E0104",
        title: "an imported world item is not in the used file",
        explanation: r#"`use "file.fab"::{a, b};` imports the world items (scenes, states,
demos, problems) named in braces, and the used file defines none of some
name. Only world items are imported by name: the vocabulary of a used
file (sorts, objects, predicates, tools, actions) is always shared.

Erroneous example:

    use "lib/desk.fab"::{dsk};

Corrected example:

    use "lib/desk.fab"::{desk};

`use "lib/desk.fab";` imports every world item; `use "lib/desk.fab" as d;`
none, reached as `d::desk`. See also E0103."#,
    },
    CodeInfo {
        code: "E0105",
        title: "unknown scene of a problem or a scene variant",
        explanation: r#"`problem p in s { … }` runs in scene `s`, and `scene v = s with { … }`
is `s` with changes; here `s` is no scene the file sees. A used file's
scene is seen when its `use` imports it (wholesale or by name) or when it
is named as `module::scene`.

Erroneous example:

    object box: object;
    scene desk { box at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1); }
    scene moved = dsk with { box at (0.5, 0.0, 0.05); }

Corrected example:

    object box: object;
    scene desk { box at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1); }
    scene moved = desk with { box at (0.5, 0.0, 0.05); }"#,
    },
    CodeInfo {
        code: "E0106",
        title: "scene variants form a cycle",
        explanation: r#"A scene is defined from another (`scene v = base with { … }`) which,
directly or through others, is defined from the first: no scene has
entries of its own to start from.

Erroneous example:

    object box: object;
    scene a = b with { box at (0.0, 0.0, 0.05); }
    scene b = a with { box at (0.1, 0.0, 0.05) size (0.1, 0.1, 0.1); }

Corrected example:

    object box: object;
    scene a = b with { box at (0.0, 0.0, 0.05); }
    scene b { box at (0.1, 0.0, 0.05) size (0.1, 0.1, 0.1); }"#,
    },
    CodeInfo {
        code: "E0201",
        title: "unknown sort",
        explanation: r#"A sort is used (as a supersort, a parameter's sort, an object's sort)
but never declared. The built-in sorts are `any`, `object`, `number`,
`integer`, `atom`, `string` and `pose`; `tool`, `part`, `side`, `end`,
`face` and `tube` come from the stdlib and need `use std::tools;` or
`use std::geometry;`.

Erroneous example:

    sort cube <: objct;

Corrected example:

    sort cube <: object;

When a declared sort has a similar name, the help line suggests it."#,
    },
    CodeInfo {
        code: "E0202",
        title: "a sort is its own supersort",
        explanation: r#"The subsort declarations form a cycle: following `<:` from the sort
leads back to it. Sorts must form a lattice without cycles, so that
"every `a` is a `b`" has one meaning and sort inference terminates.

Erroneous example:

    sort vessel <: container;
    sort container <: vessel;

Corrected example:

    sort container <: object;
    sort vessel <: container;

A sort declared without `<:` lies directly below `object`."#,
    },
    CodeInfo {
        code: "E0203",
        title: "invalid value of an enumerated sort",
        explanation: r#"A value of an enumerated sort is wrong in one of two ways: it is listed
twice in the same sort, or the sort is a subsort of an enumerated sort
that does not have this value. A subsort's values are a subset of its
supersort's, as `side <: face = left | right` is in `std::geometry`.

Erroneous example:

    sort face = left | right | front | back;
    sort side <: face = left | right | up;

`up` is not a value of `face`.

Corrected example:

    sort face = left | right | front | back;
    sort side <: face = left | right;

Add the value to the supersort, or remove it from the subsort."#,
    },
    CodeInfo {
        code: "E0204",
        title: "conflicting sorts for a variable",
        explanation: r#"A variable of a clause is used at two argument places whose sorts have
nothing in common: no sort lies below both. A variable stands for one
thing, so such a clause could never succeed; this is almost always a
mix-up of variables or of argument order.

Erroneous example:

    sort block <: object;
    sort table <: object;
    derived on(x: block, y: block);
    derived rests_on(x: block, t: table);
    grounded(X) :- on(X, _), rests_on(_, X).

`X` is a `block` in `on/2` and a `table` in `rests_on/2`.

Corrected example:

    sort block <: object;
    sort table <: object;
    derived on(x: block, y: block);
    derived rests_on(x: block, t: table);
    grounded(X) :- on(X, _), rests_on(X, _).

Uses at a sort and its subsort are fine: the variable gets the lower one."#,
    },
    CodeInfo {
        code: "E0205",
        title: "unknown object",
        explanation: r#"A lowercase name stands at an argument place whose sort is a declared
sort, but it is neither a declared object nor a value of an enumerated
sort. In faber a lowercase name in an atom is a constant (in actions, a
parameter), so a misspelt object would otherwise make the atom silently
false.

Erroneous example:

    sort block <: object;
    object a, b: block;
    derived on(x: block, y: block);
    on(a, c).

Corrected example:

    sort block <: object;
    object a, b, c: block;
    derived on(x: block, y: block);
    on(a, c).

Arguments of sort `any` or `atom` take any atom and are not checked."#,
    },
    CodeInfo {
        code: "E0206",
        title: "an argument has the wrong sort",
        explanation: r#"An argument does not belong to the sort that its predicate (or action,
or behaviour) declares for that place: an object of another sort, a
value of another enumerated sort, a number or string where an object is
expected, a compound term where an atom is expected, or an action
parameter whose sort is unrelated to the expected one.

Erroneous example:

    use std::geometry;
    sort cube <: object;
    object box1: cube;
    derived reachable(s: side);
    reachable(box1).

`box1` is a `cube`, but `reachable` takes a `side`.

Corrected example:

    use std::geometry;
    derived reachable(s: side);
    reachable(left).

See also E0204 (a variable used at two unrelated sorts)."#,
    },
    CodeInfo {
        code: "E0301",
        title: "a clause head is not callable",
        explanation: r#"The head of a clause (the part before `:-`, or the whole fact) must be
an atom such as `ready` or a compound term such as `on(a, b)`: it names
the predicate the clause defines. A variable, number, string or list
names no predicate.

Erroneous example:

    X :- member(X, [a, b]).

Corrected example:

    choice(X) :- member(X, [a, b]).

See also E0305 (a body goal that is not callable)."#,
    },
    CodeInfo {
        code: "E0302",
        title: "unknown predicate",
        explanation: r#"A goal calls a predicate that is not declared (`structural`, `spatial`,
`derived`), not defined by any clause and not built in. Calling it would
simply fail at run time, so faber reports it; the help line suggests a
declared predicate with a similar name.

Erroneous example:

    sort block <: object;
    derived clear(x: block);
    free(X) :- clera(X).

Corrected example:

    sort block <: object;
    derived clear(x: block);
    free(X) :- clear(X).

See also E0304 (the predicate exists with another number of arguments)."#,
    },
    CodeInfo {
        code: "E0303",
        title: "clauses for a spatial predicate",
        explanation: r#"A clause defines a predicate that is declared `spatial`. A spatial
predicate's meaning is its constraints over object extents, given in the
declaration's `{ … }` block, and the runtime evaluates it on each
primitive state; it cannot also be given by clauses. Define a new
`derived` predicate in terms of it instead.

Erroneous example:

    use std::geometry;
    sort cube <: object;
    object c1, c2: cube;
    behind(c1, c2).

Corrected example:

    use std::geometry;
    derived hidden(a: object, b: object);
    hidden(A, B) :- behind(A, B).

See also E0402 (constraints on a predicate that is not spatial)."#,
    },
    CodeInfo {
        code: "E0304",
        title: "wrong number of arguments",
        explanation: r#"A goal calls a predicate with a number of arguments for which it is not
defined, while the same name is defined with other arities. In Prolog
`on/1` and `on/2` are different predicates, so the call would fail; the
note lists the arities that exist.

Erroneous example:

    sort block <: object;
    derived on(x: block, y: block);
    above(X) :- on(X).

Corrected example:

    sort block <: object;
    derived on(x: block, y: block);
    above(X) :- on(X, _).

See also E0302 (no predicate of that name at all)."#,
    },
    CodeInfo {
        code: "E0305",
        title: "not an atom or goal",
        explanation: r#"A number, string or list stands where a goal or an atom is needed: in
a clause body, in an action's precondition or effect, or in a problem's
`init:` or `goal:`. These places hold atoms of predicates such as
`clear(x)`; a number or a list cannot be called or be a fact.

Erroneous example:

    sort block <: object;
    derived clear(x: block);
    ready(X) :- clear(X), 42.

Corrected example:

    sort block <: object;
    derived clear(x: block);
    ready(X) :- clear(X), X \= 42.

See also E0301 (a clause head that is not callable)."#,
    },
    CodeInfo {
        code: "E0306",
        title: "a built-in predicate is redefined",
        explanation: r#"A declaration or a clause defines a predicate that is built into the
Horn-clause engine (`length/2`, `is/2`, `findall/3`, …) or one of the list
predicates of the stdlib's `lists.fab`, which the engine loads itself
(`member/2`, `append/3`, …). Clauses for it would clash with the engine's.

Erroneous example:

    length([], 0).
    length([_|T], N) :- length(T, M), N is M + 1.

Corrected example:

    size([], 0).
    size([_|T], N) :- size(T, M), N is M + 1.

Choose a name of your own for the predicate."#,
    },
    CodeInfo {
        code: "E0307",
        title: "directives are not part of faber",
        explanation: r#"A `.fab` file contains a directive, `:- goal.`. Directives run goals
while a Prolog file is loaded; a faber file is a declarative description
that is checked and compiled, never executed on loading, so there is no
time at which the goal could run.

Erroneous example:

    :- initialization(main).
    main :- true.

Corrected example:

    main :- true.

State facts and rules as clauses and run goals with `faber query`.
Directives are accepted in plain Prolog (`.pl`) files."#,
    },
    CodeInfo {
        code: "E0401",
        title: "a spatial predicate has no definition",
        explanation: r#"A predicate is declared `spatial` but has no `{ … }` block. A spatial
predicate is true of a state when its linear constraints over the
parameters' extents hold; without constraints the runtime cannot decide
it, and `solve` cannot compute a target pose from it.

Erroneous example:

    spatial left_of(a: object, b: object);

Corrected example:

    spatial left_of(a: object, b: object) {
        a.xmax <= b.xmin;
    }

If the predicate is meant to be given by clauses, declare it `derived`."#,
    },
    CodeInfo {
        code: "E0402",
        title: "constraints on a predicate that is not spatial",
        explanation: r#"A `structural` or `derived` predicate has a `{ … }` block of
constraints or a `tolerance`. Only spatial predicates are defined by
constraints over object extents; structural facts are derived from tool
definitions, and derived predicates are defined by clauses.

Erroneous example:

    derived left_of(a: object, b: object) {
        a.xmax <= b.xmin;
    }

Corrected example:

    spatial left_of(a: object, b: object) {
        a.xmax <= b.xmin;
    }

See also E0303 (clauses for a spatial predicate)."#,
    },
    CodeInfo {
        code: "E0403",
        title: "a spatial parameter has no name",
        explanation: r#"A parameter of a spatial predicate is given only by its sort. The
constraints refer to parameters by name (`a.xmin`), so every parameter
of a spatial predicate needs one, even if the constraints happen not to
use it.

Erroneous example:

    spatial far_back(a: object, object) {
        a.ymin >= 0.5;
    }

Corrected example:

    spatial far_back(a: object, b: object) {
        a.ymin >= b.ymax + 0.5;
    }

See also E0601 (the same for actions)."#,
    },
    CodeInfo {
        code: "E0404",
        title: "not a parameter of the spatial predicate",
        explanation: r#"A spatial constraint (or a `match`) refers to a name that is not one
of the predicate's parameters, or uses a parameter alone where a number
is needed. Constraints are linear in the parameters' extents: each
name must be a parameter followed by an attribute, as in `a.xmin`.

Erroneous example:

    spatial left_of(a: object, b: object) {
        a.xmax <= c.xmin;
    }

Corrected example:

    spatial left_of(a: object, b: object) {
        a.xmax <= b.xmin;
    }

See also E0405 (an unknown attribute after the `.`)."#,
    },
    CodeInfo {
        code: "E0405",
        title: "unknown extent attribute",
        explanation: r#"A spatial constraint names an attribute that an extent does not have.
A primitive state gives each object its extent in the table plane, and
the attributes are `xmin`, `xmax`, `ymin`, `ymax` (the corners), `xmid`,
`ymid` (the centre) and `xsize`, `ysize` (the sizes).

Erroneous example:

    spatial centred(a: object, b: object) {
        a.xcentre = b.xcentre;
    }

Corrected example:

    spatial centred(a: object, b: object) tolerance 0.01 {
        a.xmid ~= b.xmid;
    }"#,
    },
    CodeInfo {
        code: "E0406",
        title: "a spatial constraint is not linear",
        explanation: r#"A spatial constraint multiplies two extents, divides by an extent, or
divides by zero. Spatial definitions must be linear in the extents so
that the runtime can test them exactly and `solve` can find a target pose
with a linear program. Multiply and divide extents only by numbers.

Erroneous example:

    spatial much_wider(a: object, b: object) {
        a.xsize >= b.xsize * b.xsize;
    }

Corrected example:

    spatial much_wider(a: object, b: object) {
        a.xsize >= 2 * b.xsize;
    }"#,
    },
    CodeInfo {
        code: "E0407",
        title: "match on a parameter that is not enumerated",
        explanation: r#"A spatial definition uses `match p { … }` on a parameter whose sort is
not enumerated. A match gives one set of constraints per value of the
parameter's sort, so the sort must list its values, as `side = left |
right` does in `std::geometry`.

Erroneous example:

    spatial beside(a: object, b: object) {
        match b {
            left => a.xmax <= b.xmin;
        }
    }

Corrected example:

    use std::geometry;
    spatial beside(a: object, b: object, s: side) {
        match s {
            left => a.xmax <= b.xmin;
            right => a.xmin >= b.xmax;
        }
    }"#,
    },
    CodeInfo {
        code: "E0408",
        title: "a case is not a value of the matched sort",
        explanation: r#"A case of a `match` in a spatial definition names a value that the
matched parameter's sort does not have (here `side` is `left | right`).
The case could never be chosen: a misspelt value, or the wrong parameter.

Erroneous example:

    use std::geometry;
    spatial beside(a: object, b: object, s: side) {
        match s {
            left => a.xmax <= b.xmin;
            right => a.xmin >= b.xmax;
            up => a.ymin >= b.ymax;
        }
    }

Corrected example:

    use std::geometry;
    spatial beside(a: object, b: object, s: side) {
        match s {
            left => a.xmax <= b.xmin;
            right => a.xmin >= b.xmax;
        }
    }"#,
    },
    CodeInfo {
        code: "E0409",
        title: "a case is given twice",
        explanation: r#"A `match` in a spatial definition has two cases for the same value.
Each value has exactly one set of constraints; to require several
constraints for a value, list them in its one case, separated by `,`.

Erroneous example:

    use std::geometry;
    spatial beside(a: object, b: object, s: side) {
        match s {
            left => a.xmax <= b.xmin;
            right => a.xmin >= b.xmax;
            left => a.ymid ~= b.ymid;
        }
    }

Corrected example:

    use std::geometry;
    spatial beside(a: object, b: object, s: side) {
        match s {
            left => a.xmax <= b.xmin, a.ymid ~= b.ymid;
            right => a.xmin >= b.xmax;
        }
    }"#,
    },
    CodeInfo {
        code: "E0410",
        title: "the cases do not cover the sort",
        explanation: r#"A `match` in a spatial definition has no case for some values of the
matched sort. The predicate would have no meaning for those values, and
`solve` could not compute a pose for them. The message lists the
missing values.

Erroneous example:

    use std::geometry;
    spatial beside(a: object, b: object, s: side) {
        match s {
            left => a.xmax <= b.xmin;
        }
    }

Corrected example:

    use std::geometry;
    spatial beside(a: object, b: object, s: side) {
        match s {
            left => a.xmax <= b.xmin;
            right => a.xmin >= b.xmax;
        }
    }"#,
    },
    CodeInfo {
        code: "E0411",
        title: "negative tolerance",
        explanation: r#"The `tolerance` of a spatial definition is negative. The tolerance is
how far apart (in metres) the two sides of `~=` may be and still count as
equal; a negative one would make every `~=` unsatisfiable. Without a
`tolerance`, `~=` allows 0.001.

Erroneous example:

    spatial level(a: object, b: object) tolerance -0.01 {
        a.ymin ~= b.ymin;
    }

Corrected example:

    spatial level(a: object, b: object) tolerance 0.01 {
        a.ymin ~= b.ymin;
    }"#,
    },
    CodeInfo {
        code: "E0412",
        title: "a strict comparison in a spatial definition",
        explanation: r#"A spatial constraint uses `<` or `>`. A spatial predicate is both
tested on measured extents and solved for (`solve p(…)` in an action's
`does:` asks for a pose that makes it true). The solver, like linear
programming, works on closed regions and finds targets on their
boundary, which a strict comparison excludes; and on measured extents
the boundary has no width, so `<` would mean `<=` anyway.

Erroneous example:

    spatial left_of(a: object, b: object) { a.xmax < b.xmin; }

Corrected example:

    spatial left_of(a: object, b: object) { a.xmax <= b.xmin - 0.01; }

For a clearance, subtract a margin, as above, rather than rely on `<`."#,
    },
    CodeInfo {
        code: "E0501",
        title: "tools need the sorts `tool` and `part`",
        explanation: r#"The file defines a tool, but the sorts `tool` and `part` are not
declared. Every tool becomes an object of sort `tool` and each of its
parts an object of sort `part`, and the structural facts derived from it
(`attached`, `handle_of`, …) are predicates of `std::tools`.

Erroneous example:

    tool stick {
        part handle: bar(0.30, 0.02, 0.02);
    }

Corrected example:

    use std::tools;
    tool stick {
        part handle: bar(0.30, 0.02, 0.02);
    }"#,
    },
    CodeInfo {
        code: "E0502",
        title: "invalid size expression in a tool",
        explanation: r#"A size or angle of a tool part, or an argument of a tool instance,
cannot be evaluated: it names something that is not a parameter of the
tool family, refers to an object's extent (`x.xmin`), or divides by
zero. Tool sizes are arithmetic over numbers and the family's parameters,
evaluated when each instance is made.

Erroneous example:

    use std::tools;
    tool hook(reach: number) {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(width, 0.02, 0.02) attached to handle at back, side right, angle right_angle;
    }
    tool hook_a = hook(0.05);

Corrected example:

    use std::tools;
    tool hook(reach: number) {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(reach, 0.02, 0.02) attached to handle at back, side right, angle right_angle;
    }
    tool hook_a = hook(0.05);"#,
    },
    CodeInfo {
        code: "E0503",
        title: "wrong number of arguments for a tool family",
        explanation: r#"A tool instance (`tool NAME = FAMILY(…);`) gives a different number of
arguments than the family has parameters. Each argument is the value of
the parameter at the same place.

Erroneous example:

    use std::tools;
    tool stick(length: number) {
        part handle: bar(length, 0.02, 0.02);
    }
    tool long_stick = stick(0.5, 0.02);

Corrected example:

    use std::tools;
    tool stick(length: number) {
        part handle: bar(length, 0.02, 0.02);
    }
    tool long_stick = stick(0.5);

See also E0504 (an unknown family)."#,
    },
    CodeInfo {
        code: "E0504",
        title: "unknown tool family",
        explanation: r#"A tool instance (`tool NAME = FAMILY(…);`) names a family that is not
defined. A family is a `tool` definition with parameters, such as
`tool right_hook(reach: number, thickness: number) { … }`; a tool
without parameters is a single tool and cannot be instantiated.

Erroneous example:

    use std::tools;
    tool stick(length: number) {
        part handle: bar(length, 0.02, 0.02);
    }
    tool long_stick = stik(0.5);

Corrected example:

    use std::tools;
    tool stick(length: number) {
        part handle: bar(length, 0.02, 0.02);
    }
    tool long_stick = stick(0.5);"#,
    },
    CodeInfo {
        code: "E0505",
        title: "attached to an unknown or later part",
        explanation: r#"A part is `attached to` a name that is not a part listed before it in
the same tool. Parts are attached in order, starting from the handle (the
first part), so that every tool is a tree hanging from its handle.

Erroneous example:

    use std::tools;
    tool hook {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.05, 0.02, 0.02) attached to shaft at back, side right, angle right_angle;
    }

Corrected example:

    use std::tools;
    tool hook {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.05, 0.02, 0.02) attached to handle at back, side right, angle right_angle;
    }"#,
    },
    CodeInfo {
        code: "E0506",
        title: "invalid tool structure",
        explanation: r#"A tool's parts do not form a handle with parts hanging from it: the
tool has no parts at all, its first part (the handle) is attached to
something, or a later part is attached to nothing. The first part is the
handle; every other part needs `attached to PART at END, side SIDE,
angle ANGLE`, which is what the structural facts are derived from.

Erroneous example:

    use std::tools;
    tool hook {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.05, 0.02, 0.02);
    }

Corrected example:

    use std::tools;
    tool hook {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.05, 0.02, 0.02) attached to handle at back, side right, angle right_angle;
    }"#,
    },
    CodeInfo {
        code: "E0507",
        title: "invalid end, side or angle of an attachment",
        explanation: r#"An attachment of a tool part names an end that is not `front` or
`back`, a side that is not `left` or `right`, or an angle that is not
`right_angle`, `acute`, `obtuse` or a number of degrees strictly between
0 and 180. These become the `attached_end`, `attached_side` and
`attached_angle` facts that the learner reasons with.

Erroneous example:

    use std::tools;
    tool hook {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.05, 0.02, 0.02) attached to handle at top, side right, angle 90;
    }

Corrected example:

    use std::tools;
    tool hook {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.05, 0.02, 0.02) attached to handle at back, side right, angle 90;
    }"#,
    },
    CodeInfo {
        code: "E0508",
        title: "invalid part shape or tool parameter",
        explanation: r#"A tool definition is malformed: a part has a shape other than `bar`, a
`bar` does not have exactly three sizes (length, width, height in
metres), or a parameter of a tool family is unnamed or not of sort
`number`. The simulator builds each part as a box from its three sizes.

Erroneous example:

    use std::tools;
    tool stick {
        part handle: rod(0.30, 0.02);
    }

Corrected example:

    use std::tools;
    tool stick {
        part handle: bar(0.30, 0.02, 0.02);
    }"#,
    },
    CodeInfo {
        code: "E0509",
        title: "a size is not positive",
        explanation: r#"A size of a tool part, or the `size` of an object placed in a scene, is
zero or negative. Sizes are in metres and every object must take up
space: the simulator builds a collision shape from them, and the
structural `narrower` facts compare them.

Erroneous example:

    use std::tools;
    tool stick {
        part handle: bar(0.30, 0.0, 0.02);
    }

Corrected example:

    use std::tools;
    tool stick {
        part handle: bar(0.30, 0.02, 0.02);
    }"#,
    },
    CodeInfo {
        code: "E0510",
        title: "an attached part would hang off its base",
        explanation: r#"An attachment places a part by a distance or a percentage from an end
of its base (`at 0.1 from back`, `at 50 percent from front`), and the
part would reach past an end: the distance is negative or more than the
base's length less the part's width, or the percentage is outside
[0, 100]. The distance is from the end to the part's near face, so 0 is
flush with the end. A family's positions are checked in each instance,
where the sizes are known.

Erroneous example:

    use std::tools;
    tool t_bar {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.10, 0.02, 0.02) attached to handle at 0.39 from back, across, angle right_angle;
    }

Corrected example:

    use std::tools;
    tool t_bar {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.10, 0.02, 0.02) attached to handle at 0.05 from back, across, angle right_angle;
    }"#,
    },
    CodeInfo {
        code: "E0511",
        title: "unknown object in a scene or state",
        explanation: r#"A scene places, or a state gives an extent to, a name that is not a
declared object or tool. Scenes and states describe the objects of the
domain; a misspelt name would otherwise leave the real object unplaced.
The objects of a tool's parts are named `TOOL_PART`, e.g. `hook_a_handle`.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube2: (0.0, 0.5, 0.05, 0.55);
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube1: (0.0, 0.5, 0.05, 0.55);
    }"#,
    },
    CodeInfo {
        code: "E0512",
        title: "invalid property value",
        explanation: r#"A property in a scene, or a noise setting of a learning task, has a
value of the wrong form or out of range. The forms are: `at (x, y, z)`,
`size (x, y, z)`, `yaw DEGREES`, `mass KG` (positive), `shape box` or
`shape tube(WALL)`; for a camera `at (x, y, z)`, `resolution (W, H)`
(whole numbers from 1 to 8192) and `noise gaussian(MEAN, SD)` with a
non-negative standard deviation.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5) size (0.05, 0.05, 0.05);
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05);
    }"#,
    },
    CodeInfo {
        code: "E0513",
        title: "unknown property",
        explanation: r#"A scene entry has a property faber does not know. An object placed in a
scene takes `at`, `size`, `yaw`, `mass` and `shape`; a camera takes `at`,
`resolution` and `noise`. An unknown property is reported rather than
ignored so that a misspelling does not silently lose a setting.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05) weight 0.1;
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05) mass 0.1;
    }"#,
    },
    CodeInfo {
        code: "E0514",
        title: "a tool is given a size",
        explanation: r#"A scene gives a `size` to a tool. A tool's shape and size come from its
definition (its parts' bars), so a second size in the scene could only
contradict it. Give a tool just its position (and optionally `yaw`).

Erroneous example:

    use std::tools;
    tool stick {
        part handle: bar(0.30, 0.02, 0.02);
    }
    scene world {
        stick at (0.3, 0.3, 0.01) size (0.30, 0.02, 0.02);
    }

Corrected example:

    use std::tools;
    tool stick {
        part handle: bar(0.30, 0.02, 0.02);
    }
    scene world {
        stick at (0.3, 0.3, 0.01);
    }"#,
    },
    CodeInfo {
        code: "E0515",
        title: "a placed object lacks a position or size",
        explanation: r#"An object placed in a scene has no `at (x, y, z)`, or (for an object
that is not a tool) no `size (x, y, z)`. The simulator needs both to put
the object into the world; a tool's size comes from its definition.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5, 0.025);
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05);
    }"#,
    },
    CodeInfo {
        code: "E0516",
        title: "an object is placed twice in a scene",
        explanation: r#"The same object appears in two entries of one scene. An object is in
one place at a time; give all its properties in a single entry.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05);
        cube1 mass 0.1;
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    scene world {
        cube1 at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05) mass 0.1;
    }"#,
    },
    CodeInfo {
        code: "E0517",
        title: "a scene has more than one robot, camera or default entry",
        explanation: r#"A scene has two `robot` entries, two `camera` entries or two `default`
entries. A scene describes one robot (its URDF file) seen by one camera,
as in the paper's set-up; the runtime has a single observation per state.
Its `default` entry sets the friction and restitution of every object
that sets none.

Erroneous example:

    scene world {
        camera overhead at (0.0, 0.6, 1.5);
        camera side at (1.0, 0.6, 0.5);
    }

Corrected example:

    scene world {
        camera overhead at (0.0, 0.6, 1.5);
    }"#,
    },
    CodeInfo {
        code: "E0518",
        title: "two objects of a scene interpenetrate",
        explanation: r#"Two placed objects overlap by more than 1 mm: their boxes (a tube's two
walls, a tool's parts) share volume. Objects may touch. A box's `at` is
its centre and its `size` its extent along x, y and z at yaw 0; a tool's
`at` is the centre of its handle, which at yaw 0 runs along y with its
back end away from the robot (see docs/language.md). The simulator would
push overlapping objects apart at its first step.

Erroneous example:

    object a, b: object;
    scene s {
        a at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1);
        b at (0.08, 0.0, 0.05) size (0.1, 0.1, 0.1);
    }

Corrected example:

    object a, b: object;
    scene s {
        a at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1);
        b at (0.1, 0.0, 0.05) size (0.1, 0.1, 0.1);
    }"#,
    },
    CodeInfo {
        code: "E0521",
        title: "an extent does not have four numbers",
        explanation: r#"An entry of a state gives an object an extent with other than four
numbers. A primitive state gives each object its extent in the table
plane as the two corners `(xmin, ymin, xmax, ymax)`, in metres.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube1: (0.0, 0.5, 0.05);
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube1: (0.0, 0.5, 0.05, 0.55);
    }

See also E0522 (the corners in the wrong order)."#,
    },
    CodeInfo {
        code: "E0522",
        title: "an extent's minimum lies beyond its maximum",
        explanation: r#"An extent in a state has `xmin > xmax` or `ymin > ymax`. The four
numbers are `(xmin, ymin, xmax, ymax)`: both minima first, then both
maxima. A common slip is giving the far corner first.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube1: (0.05, 0.55, 0.0, 0.5);
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube1: (0.0, 0.5, 0.05, 0.55);
    }"#,
    },
    CodeInfo {
        code: "E0523",
        title: "an object has two extents in a state",
        explanation: r#"A state gives the same object two extents. A primitive state is a
snapshot: each object has one extent in it.

Erroneous example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube1: (0.0, 0.5, 0.05, 0.55);
        cube1: (0.1, 0.5, 0.15, 0.55);
    }

Corrected example:

    sort cube <: object;
    object cube1: cube;
    state seen {
        cube1: (0.0, 0.5, 0.05, 0.55);
    }"#,
    },
    CodeInfo {
        code: "E0524",
        title: "a camera that sees nothing",
        explanation: r#"A scene's camera looks straight down from its position with its field of
view (`fov`, horizontal, in degrees; the vertical follows from the
resolution's aspect). It must stand above the table (a positive z) and its
view of the table plane must cover at least part of an object of the scene:
a camera that sees nothing gives perception nothing to find.

Erroneous example:

    sort table <: object;
    object bench: table;
    scene s {
        camera top at (5.0, 5.0, 1.0) resolution (320, 240) fov 40;
        bench at (0.0, 0.5, -0.02) size (1.2, 0.8, 0.04);
    }

Corrected example:

    sort table <: object;
    object bench: table;
    scene s {
        camera top at (0.0, 0.5, 1.0) resolution (320, 240) fov 40;
        bench at (0.0, 0.5, -0.02) size (1.2, 0.8, 0.04);
    }"#,
    },
    CodeInfo {
        code: "E0601",
        title: "an action parameter has no name",
        explanation: r#"A parameter of an action is given only by its sort. The preconditions,
effects and behaviour calls refer to parameters by name, so every
parameter of an action needs one: `x: block`.

Erroneous example:

    sort block <: object;
    fluent handempty;
    action rest(block) {
        add: handempty;
    }

Corrected example:

    sort block <: object;
    fluent handempty;
    action rest(x: block) {
        add: handempty;
    }

See also E0403 (the same for spatial predicates)."#,
    },
    CodeInfo {
        code: "E0602",
        title: "a variable in an action",
        explanation: r#"An action's precondition, effect or behaviour call contains a Prolog
variable (an uppercase name). Action schemas are STRIPS: every name in
them is a declared parameter, written in lowercase, or a constant, so
that each grounding of the parameters gives a ground action.

Erroneous example:

    sort block <: object;
    derived clear(x: block);
    fluent holding(x: block);
    action grab(x: block) {
        pre: clear(X);
        add: holding(x);
    }

Corrected example:

    sort block <: object;
    derived clear(x: block);
    fluent holding(x: block);
    action grab(x: block) {
        pre: clear(x);
        add: holding(x);
    }"#,
    },
    CodeInfo {
        code: "E0603",
        title: "an action changes a structural fact",
        explanation: r#"An action adds or deletes an atom of a `structural` predicate.
Structural facts describe what objects are (how a tool's parts are
attached, which part is narrower) and are derived from tool definitions;
no action changes them, and the planner relies on that. Declare the
predicate `fluent` if actions are meant to change it.

Erroneous example:

    use std::tools;
    action weld(a: part, b: part) {
        add: attached(a, b);
    }

Corrected example:

    use std::tools;
    fluent welded(a: part, b: part);
    action weld(a: part, b: part) {
        add: welded(a, b);
    }"#,
    },
    CodeInfo {
        code: "E0604",
        title: "a built-in predicate as an effect",
        explanation: r#"An action's `add:` or `del:` holds an atom of a built-in predicate.
Effects change the state, which is a set of atoms of declared predicates;
a built-in such as `=/2` or `true/0` is computed, not stored, so it
cannot be added or deleted. (E0608 is reported for the same atom.)

Erroneous example:

    sort block <: object;
    fluent clear(x: block);
    action wipe(x: block, y: block) {
        add: clear(x), x = y;
    }

Corrected example:

    sort block <: object;
    fluent clear(x: block);
    action wipe(x: block, y: block) {
        pre: x = y;
        add: clear(x);
    }"#,
    },
    CodeInfo {
        code: "E0605",
        title: "unknown behaviour",
        explanation: r#"An action's `does:` calls a behaviour that is not declared. Behaviours
are the skills of the sequencing layer that run an action (`grasp`,
`move_held`, …); each is declared with its parameters, as in
`behaviour grasp(o: object);`, and implemented by the backend.

Erroneous example:

    fluent holding(o: object);
    behaviour grasp(o: object);
    action pick(o: object) {
        add: holding(o);
        does: grab(o);
    }

Corrected example:

    fluent holding(o: object);
    behaviour grasp(o: object);
    action pick(o: object) {
        add: holding(o);
        does: grasp(o);
    }"#,
    },
    CodeInfo {
        code: "E0606",
        title: "wrong number of arguments for a behaviour",
        explanation: r#"A behaviour call in an action's `does:` gives a different number of
arguments than the behaviour declares. The second label points at the
declaration.

Erroneous example:

    fluent holding(o: object);
    behaviour grasp(o: object);
    action pick(o: object, p: object) {
        add: holding(o);
        does: grasp(o, p);
    }

Corrected example:

    fluent holding(o: object);
    behaviour grasp(o: object);
    action pick(o: object, p: object) {
        add: holding(o);
        does: grasp(o);
    }"#,
    },
    CodeInfo {
        code: "E0607",
        title: "`solve` and `pose` arguments do not match",
        explanation: r#"A behaviour argument declared with sort `pose` is given a plain term,
or `solve LITERAL` is given for an argument of another sort. `solve`
computes a numeric target pose from the spatial literals of its atom, so
it fits exactly the parameters of sort `pose`.

Erroneous example:

    use std::geometry;
    fluent placed(o: object);
    behaviour move_to(o: object, target: object);
    action place(o: object, b: object) {
        add: placed(o);
        does: move_to(o, solve behind(o, b));
    }

Corrected example:

    use std::geometry;
    fluent placed(o: object);
    behaviour move_to(o: object, target: pose);
    action place(o: object, b: object) {
        add: placed(o);
        does: move_to(o, solve behind(o, b));
    }"#,
    },
    CodeInfo {
        code: "E0608",
        title: "a built-in predicate in an action or fact",
        explanation: r#"An action's precondition or effect, or an atom of a problem, demo or
example, uses a built-in predicate. Actions and facts are about declared
predicates; the only built-ins allowed in preconditions are `x = y` and
`x \= y` between parameters.

Erroneous example:

    sort block <: object;
    fluent on(x: block, y: block);
    action split(x: block, y: block) {
        pre: on(x, y), x \== y;
        del: on(x, y);
    }

Corrected example:

    sort block <: object;
    fluent on(x: block, y: block);
    action split(x: block, y: block) {
        pre: on(x, y), x \= y;
        del: on(x, y);
    }"#,
    },
    CodeInfo {
        code: "E0610",
        title: "a variable in a ground atom",
        explanation: r#"An atom that must be ground (in a problem's `init:` or `goal:`, a
demo's action, or an example of a hypothesis) contains a variable. These
atoms are facts about particular objects; name the objects.

Erroneous example:

    sort block <: object;
    object a: block;
    derived clear(x: block);
    problem tidy {
        init: clear(X);
        goal: clear(a);
    }

Corrected example:

    sort block <: object;
    object a: block;
    derived clear(x: block);
    problem tidy {
        init: clear(a);
        goal: clear(a);
    }"#,
    },
    CodeInfo {
        code: "E0611",
        title: "an action changes a derived predicate",
        explanation: r#"An action adds or deletes an atom of a `derived` predicate. A derived
predicate is defined by its clauses and evaluated in every state (PDDL's
axioms): it holds exactly when a rule derives it. Declare it `fluent` if
actions change it, or let the action change what its rules read.

Erroneous example:

    fluent on(x: object, y: object);
    derived above(x: object, y: object);
    above(X, Y) :- on(X, Y).
    action put(x: object, y: object) {
        add: above(x, y);
    }

Corrected example:

    fluent on(x: object, y: object);
    derived above(x: object, y: object);
    above(X, Y) :- on(X, Y).
    action put(x: object, y: object) {
        add: on(x, y);
    }"#,
    },
    CodeInfo {
        code: "E0612",
        title: "a fluent defined by a rule",
        explanation: r#"A clause with a body has a `fluent` predicate as its head. Fluents are
what actions add and delete; a predicate defined by rules is `derived`,
and the planner evaluates its rules in every state. (Facts of a fluent,
clauses without a body, are initial atoms and are allowed.)

Erroneous example:

    sort block <: object;
    fluent on(x: block, y: block);
    fluent above(x: block, y: block);
    above(X, Y) :- on(X, Y).

Corrected example:

    sort block <: object;
    fluent on(x: block, y: block);
    derived above(x: block, y: block);
    above(X, Y) :- on(X, Y)."#,
    },
    CodeInfo {
        code: "E0613",
        title: "derived predicates that are not stratified",
        explanation: r#"The rules of a derived predicate depend on it through a negation
(`\+ p`), directly or through other derived predicates. The
planner and the validator evaluate derived predicates stratum by stratum,
each `not` reading a stratum already finished; with a cycle through a
negation no such order exists and the rules have no single meaning in a
state.

Erroneous example:

    sort block <: object;
    fluent on(x: block, y: block);
    derived free(x: block);
    derived held(x: block);
    free(X) :- on(X, _), \+ held(X).
    held(X) :- on(X, _), \+ free(X).

Corrected example:

    sort block <: object;
    fluent on(x: block, y: block);
    fluent held(x: block);
    derived free(x: block);
    free(X) :- on(X, _), \+ held(X)."#,
    },
    CodeInfo {
        code: "E0616",
        title: "a goal condition cannot be evaluated",
        explanation: r#"A goal with variables (`goal: held(C) where C: cube, in_box(C, bin);`)
is resolved by the compiler to the one object that meets its conditions
in the initial state, so the planner sees a ground goal. Each variable
needs a sort (`C: cube`), and each condition must be a fact of `init:` or
of the domain, or a spatial predicate measured on the problem's scene
(`problem p in scene`). Predicates defined by rules are not evaluated.

Erroneous example:

    object a, bin: object;
    fluent held(o: object);
    problem p { goal: held(C) where in_bin(C); }

Corrected example:

    object a, bin: object;
    fluent held(o: object);
    fluent in_bin(o: object);
    problem p { init: in_bin(a); goal: held(C) where C: object, in_bin(C); }"#,
    },
    CodeInfo {
        code: "E0617",
        title: "a goal's conditions do not single out one object",
        explanation: r#"The conditions of a goal with variables (`where …`) are met by no
assignment of objects in the initial state, or by more than one. A STRIPS
goal is one conjunction of ground atoms, so the compiler needs exactly
one; the message shows the first two choices when there are several.

Erroneous example:

    object a, b: object;
    fluent held(o: object);
    fluent in_bin(o: object);
    problem p { init: in_bin(a), in_bin(b); goal: held(C) where C: object, in_bin(C); }

Corrected example:

    object a, b: object;
    fluent held(o: object);
    fluent in_bin(o: object);
    problem p { init: in_bin(a); goal: held(C) where C: object, in_bin(C); }"#,
    },
    CodeInfo {
        code: "E0618",
        title: "an initial atom of a predicate defined by rules",
        explanation: r#"A problem's `init:` holds an atom of a `derived` predicate that has
rules. Its rules decide it in every state (PDDL's axioms), the initial
state included, so the planner cannot take it as given and refuses the
problem. State the facts the rules read instead.

Erroneous example:

    sort block <: object;
    object a, b: block;
    fluent on(x: block, y: block);
    derived above(x: block, y: block);
    above(X, Y) :- on(X, Y).
    problem p { init: above(a, b); goal: above(a, b); }

Corrected example:

    sort block <: object;
    object a, b: block;
    fluent on(x: block, y: block);
    derived above(x: block, y: block);
    above(X, Y) :- on(X, Y).
    problem p { init: on(a, b); goal: above(a, b); }"#,
    },
    CodeInfo {
        code: "E0701",
        title: "unknown scene in a demo",
        explanation: r#"A demo's `scene NAME;` names a scene that is not defined (or that has
errors of its own). The scene is the world in which the teacher's
demonstration is replayed.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown {
        scene desk; action wipe(a); state { a: (0.0, 0.5, 0.1, 0.6); }
    }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    scene desk { a at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05); }
    demo shown {
        scene desk; action wipe(a); state { a: (0.0, 0.5, 0.1, 0.6); }
    }"#,
    },
    CodeInfo {
        code: "E0702",
        title: "invalid action call in a demo",
        explanation: r#"A demo's `action …;` is not a call of a declared action with the right
number of arguments. The demo's action is the one the teacher showed; its
ground arguments say which objects were involved.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown {
        action wpe(a);
        state { a: (0.0, 0.5, 0.05, 0.55); }
    }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown {
        action wipe(a);
        state { a: (0.0, 0.5, 0.05, 0.55); }
    }"#,
    },
    CodeInfo {
        code: "E0703",
        title: "unknown state",
        explanation: r#"A demo's `state NAME;` or an example's `in NAME;` names a state that is
not defined (or that has errors of its own). Define it with
`state NAME { OBJECT: (xmin, ymin, xmax, ymax); … }`, or write the state
inline in braces.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state seen; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    state seen { a: (0.0, 0.5, 0.05, 0.55); }
    demo shown { action wipe(a); state seen; }"#,
    },
    CodeInfo {
        code: "E0704",
        title: "a demo lacks its action or state",
        explanation: r#"A demo has no `action …;` or no `state …`. A demonstration is the action
the teacher showed together with the primitive state observed when its
effect held; the learner builds its first hypothesis from the two.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown {
        action wipe(a);
    }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown {
        action wipe(a);
        state { a: (0.0, 0.5, 0.05, 0.55); }
    }"#,
    },
    CodeInfo {
        code: "E0711",
        title: "invalid concept to learn",
        explanation: r#"A `learn` task or a `hypothesis` names a concept that is not a declared
fluent or `derived` predicate: it is unknown, it is structural or
spatial, or it is declared with several arities. The learner produces
clauses for the concept, so it must be a fluent or derived predicate with
one arity (in practice a fluent: the demonstration's action adds it, and
no action may add a derived predicate, E0611).

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clean from shown { trials 10; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 10; }"#,
    },
    CodeInfo {
        code: "E0712",
        title: "unknown demo",
        explanation: r#"A `learn CONCEPT from DEMO` task names a demo that is not defined (or
that has errors of its own). Learning starts from the teacher's
demonstration, so the demo must exist.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from show { trials 10; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 10; }"#,
    },
    CodeInfo {
        code: "E0713",
        title: "unknown medium",
        explanation: r#"A `media` list of a learning task, or an example of a hypothesis, names
a medium other than `sim` (the simulator) and `real` (the robot, or a
second simulated world standing in for it). Learning runs its trials in
the media in the order given.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { media sim then lab; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { media sim then real; }"#,
    },
    CodeInfo {
        code: "E0714",
        title: "invalid learning setting",
        explanation: r#"A setting of a learning task is unknown, given twice, or has a value
of the wrong form: `trials`, `consecutive`, `repeats`, `offer` (whole
numbers from 1), `seed`, `camera noise`, `actuator noise` (`gaussian(M,
SD)`), `places`, `tools` (lists), and `real { friction F; camera noise …;
actuator noise …; }`, the world standing in for the robot.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { tirals 10; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 10; }"#,
    },
    CodeInfo {
        code: "E0715",
        title: "more consecutive successes than trials",
        explanation: r#"A learning task asks for more consecutive successes than it has
trials. Learning stops when `consecutive` trials in a row succeed, or
after `trials` trials; with more required successes than trials it could
never succeed. The defaults are 30 trials and 4 consecutive successes.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 3; consecutive 4; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 10; consecutive 4; }"#,
    },
    CodeInfo {
        code: "E0716",
        title: "two learning tasks for one concept",
        explanation: r#"Two `learn` items name the same concept. A concept is learned by one
task, from one demonstration, with one set of settings; a second task is
usually a copy whose settings were meant to replace the first's.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 10; }
    learn clear from shown { trials 20; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 20; }"#,
    },
    CodeInfo {
        code: "E0717",
        title: "the concept is not an effect of the demo's action",
        explanation: r#"A learning task names a concept that the action of its demo does not
add. The learner explains the demonstration: the action was shown, its
effect held in the observed state, and the first hypothesis for the
concept is what was true then. A concept the action does not add has
nothing to do with that demonstration.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    fluent dry(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn dry from shown { trials 10; }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    fluent dry(x: block);
    action wipe(x: block) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    learn clear from shown { trials 10; }"#,
    },
    CodeInfo {
        code: "E0718",
        title: "invalid place of the experiment",
        explanation: r#"A learning task's `places` names a place without a centre, an unknown
name, a place twice, or a sort that is not enumerated. A place is a value
with a `place_centre(P, X, Y)` fact (metres); name an enumerated sort
alone (all its values) or list the values.

Erroneous example:

    object a: object;
    fluent clear(x: object);
    action wipe(x: object) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    sort spot = near | far;
    place_centre(near, 0.0, 0.5).
    learn clear from shown { places spot; }

Corrected example:

    object a: object;
    fluent clear(x: object);
    action wipe(x: object) { add: clear(x); }
    demo shown { action wipe(a); state { a: (0.0, 0.5, 0.05, 0.55); } }
    sort spot = near | far;
    place_centre(near, 0.0, 0.5).
    place_centre(far, 0.0, 0.7).
    learn clear from shown { places spot; }"#,
    },
    CodeInfo {
        code: "E0719",
        title: "invalid tool pool or offer",
        explanation: r#"A learning task's `tools` names a non-tool, a tool not placed in the
demo's scene or a tool twice, or its `offer` exceeds the pool. Each trial
offers `offer` tools drawn from the pool (by default every tool placed in
the demo's scene, all of them offered).

Erroneous example:

    use std::tools;
    object bench: object;
    tool stick { part handle: bar(0.4, 0.02, 0.02); } tool rod { part handle: bar(0.3, 0.02, 0.02); }
    fluent held(t: tool); action grab(t: tool) { add: held(t); }
    scene desk { bench at (0.0, 0.5, -0.02) size (1.2, 1.0, 0.04); stick at (0.0, 0.3, 0.01); }
    demo shown { scene desk; action grab(stick); state { bench: (-0.6, 0.0, 0.6, 1.0); } }
    learn held from shown { tools stick, rod; }

Corrected example:

    use std::tools;
    object bench: object;
    tool stick { part handle: bar(0.4, 0.02, 0.02); } tool rod { part handle: bar(0.3, 0.02, 0.02); }
    fluent held(t: tool); action grab(t: tool) { add: held(t); }
    scene desk { bench at (0.0, 0.5, -0.02) size (1.2, 1.0, 0.04); stick at (0.0, 0.3, 0.01); }
    demo shown { scene desk; action grab(stick); state { bench: (-0.6, 0.0, 0.6, 1.0); } }
    learn held from shown { tools stick; offer 1; }"#,
    },
    CodeInfo {
        code: "E0721",
        title: "a hypothesis clause defines another predicate",
        explanation: r#"The `hg:` or `hs:` clause of a hypothesis has a head that is not the
hypothesis's concept. A hypothesis is the learner's most-general (hg)
and most-specific (hs) clause for one concept, so both must define it.

Erroneous example:

    sort block <: object;
    derived clear(x: block);
    derived free(x: block);
    hypothesis clear {
        hg: free(X).
        hs: clear(X) :- free(X).
    }

Corrected example:

    sort block <: object;
    derived clear(x: block);
    derived free(x: block);
    hypothesis clear {
        hg: clear(X).
        hs: clear(X) :- free(X).
    }"#,
    },
    CodeInfo {
        code: "E0722",
        title: "invalid label or trial of an example",
        explanation: r#"An example of a hypothesis has a label other than `positive` or
`negative`, or a trial number that is not a whole number from 1. An
example reads `example TRIAL LABEL MEDIUM: ATOM in STATE`, recording the
outcome of one trial that justified the hypothesis.

Erroneous example:

    sort block <: object;
    object a: block;
    derived clear(x: block);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 good sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); }
    }

Corrected example:

    sort block <: object;
    object a: block;
    derived clear(x: block);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); }
    }"#,
    },
    CodeInfo {
        code: "E0723",
        title: "an example is not an atom of the concept",
        explanation: r#"An example of a hypothesis has an atom that is not of the hypothesis's
concept with its arity. Examples are labelled instances of the concept
being learned, e.g. `tool_pose(hook_a_handle, cube)` for `tool_pose`.

Erroneous example:

    sort block <: object;
    object a: block;
    derived clear(x: block);
    derived free(x: block);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: free(a) in { a: (0.0, 0.5, 0.05, 0.55); }
    }

Corrected example:

    sort block <: object;
    object a: block;
    derived clear(x: block);
    derived free(x: block);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); }
    }"#,
    },
    CodeInfo {
        code: "E0724",
        title: "two hypotheses for one concept",
        explanation: r#"Two `hypothesis` items name the same concept. A hypothesis is the
learner's one current pair of clauses (hg, hs) for a concept with the
examples seen so far; two would leave it unclear which to refine.

Erroneous example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    hypothesis clear { hg: clear(X). hs: clear(X). }
    hypothesis clear { hg: clear(X). hs: clear(a). }

Corrected example:

    sort block <: object;
    object a: block;
    fluent clear(x: block);
    action wipe(x: block) { add: clear(x); }
    hypothesis clear { hg: clear(X). hs: clear(a). }"#,
    },
    CodeInfo {
        code: "E0725",
        title: "a trial number is given twice",
        explanation: r#"Two examples of a hypothesis (or of one `examples` block) have the
same trial number and medium. Each trial gives one example, labelled by
its outcome: the same trial twice is a copy, and with opposite labels a
contradiction.

Erroneous example:

    object a: object;
    fluent clear(x: object);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); }
        example 1 negative sim: clear(a) in { a: (0.2, 0.5, 0.25, 0.55); }
    }

Corrected example:

    object a: object;
    fluent clear(x: object);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); }
        example 2 negative sim: clear(a) in { a: (0.2, 0.5, 0.25, 0.55); }
    }"#,
    },
    CodeInfo {
        code: "E0726",
        title: "a success rate outside 0..1",
        explanation: r#"An example's `success` note is not a share between 0 and 1. The
learner repeats each simulated trial and writes the share of repeats in
which the action had its effect: `success 0.8` for 4 of 5, `success 0.0`
for none (the paper's "negative (100%)").

Erroneous example:

    object a: object;
    fluent clear(x: object);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); } success 80;
    }

Corrected example:

    object a: object;
    fluent clear(x: object);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); } success 0.8;
    }"#,
    },
    CodeInfo {
        code: "E0727",
        title: "an example notes an unknown place or tool",
        explanation: r#"An example's `place` note names something that is not a place (a value
with a `place_centre(P, X, Y)` fact), or its `tools` note something that
is not a tool. The notes record where the object was and which tools
were offered in the trial.

Erroneous example:

    use std::tools;
    tool stick { part handle: bar(0.4, 0.02, 0.02); }
    object a: object; fluent clear(x: object);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); } tools stick, a;
    }

Corrected example:

    use std::tools;
    tool stick { part handle: bar(0.4, 0.02, 0.02); }
    object a: object; fluent clear(x: object);
    hypothesis clear {
        hg: clear(X). hs: clear(X).
        example 1 positive sim: clear(a) in { a: (0.0, 0.5, 0.05, 0.55); } tools stick;
    }"#,
    },
    CodeInfo {
        code: "W0001",
        title: "a variable appears only once",
        explanation: r#"A named variable occurs only once in a clause (a singleton). It binds
nothing and constrains nothing, so it is usually a misspelling of another
variable. If it is meant to be anonymous, write `_` or begin its name
with `_`, which also documents the intent.

Erroneous example:

    sort block <: object;
    derived on(x: block, y: block);
    stacked(X) :- on(X, Y).

Corrected example:

    sort block <: object;
    derived on(x: block, y: block);
    stacked(X) :- on(X, _).

Hypothesis clauses are not checked for singletons."#,
    },
    CodeInfo {
        code: "W0004",
        title: "a spatial constraint mentions no extent",
        explanation: r#"After simplification a spatial constraint has no object extent in it,
so it is a comparison of numbers: always true or always false, whatever
the state. This is usually a typing slip such as subtracting an
attribute from itself.

Erroneous example:

    spatial wide(a: object) {
        a.xmin - a.xmin >= 0.1;
    }

Corrected example:

    spatial wide(a: object) {
        a.xmax - a.xmin >= 0.1;
    }"#,
    },
    CodeInfo {
        code: "W0511",
        title: "a placed object does not rest on anything",
        explanation: r#"A placed object's bottom is neither on the table top (z = 0, over the
table when the scene has one) nor on top of another object it lies over,
or it lies wholly off the table. The simulator would drop it. A table is
an object whose top is at z = 0 and whose bottom is below it. A box
resting on the table has `z` = half its height; a tool, half its handle's
height.

Erroneous example:

    object box: object;
    scene s {
        box at (0.0, 0.5, 0.075) size (0.05, 0.05, 0.05);
    }

Corrected example:

    object box: object;
    scene s {
        box at (0.0, 0.5, 0.025) size (0.05, 0.05, 0.05);
    }"#,
    },
    CodeInfo {
        code: "W0512",
        title: "a placed object is partly off the table",
        explanation: r#"An object rests on the table top but part of its outline lies beyond
the table's edge. In the simulator it would tip over the edge or hang in
the air. A tool's handle runs along y at yaw 0, centred on its `at`.

Erroneous example:

    object bench, box: object;
    scene s {
        bench at (0.0, 0.6, -0.02) size (1.2, 0.8, 0.04);
        box at (0.0, 0.2, 0.025) size (0.05, 0.05, 0.05);
    }

Corrected example:

    object bench, box: object;
    scene s {
        bench at (0.0, 0.6, -0.02) size (1.2, 0.8, 0.04);
        box at (0.0, 0.3, 0.025) size (0.05, 0.05, 0.05);
    }"#,
    },
    CodeInfo {
        code: "W0521",
        title: "a part's perceived extent does not fit its definition",
        explanation: r#"A state gives a tool part an extent that its bar cannot show at any
yaw, allowing 1 cm for perception: at yaw φ a bar of length L and width
W spans L |sin φ| + W |cos φ| along x and L |cos φ| + W |sin φ| along y.
Either the state or the tool's definition is wrong, and the learner would
generalise over a tool that does not exist.

Erroneous example:

    use std::tools;
    tool stick {
        part handle: bar(0.40, 0.02, 0.02);
    }
    state seen {
        stick_handle: (0.0, 0.4, 0.1, 0.5);
    }

Corrected example:

    use std::tools;
    tool stick {
        part handle: bar(0.40, 0.02, 0.02);
    }
    state seen {
        stick_handle: (0.0, 0.4, 0.02, 0.8);
    }"#,
    },
    CodeInfo {
        code: "W0522",
        title: "a hook is seen on the other side of its handle",
        explanation: r#"A state shows a part attached near an end of its base on the other side
of the base than the tool's definition says (looking along the base toward
that end): the mirror image of the tool, which is a different tool.

Erroneous example:

    use std::tools;
    tool hook_r {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.06, 0.012, 0.02) attached to handle at back, side right, angle right_angle;
    }
    state seen { hook_r_handle: (0.0, 0.4, 0.02, 0.8); hook_r_hook: (-0.06, 0.788, 0.0, 0.8); }

Corrected example:

    use std::tools;
    tool hook_r {
        part handle: bar(0.40, 0.02, 0.02);
        part hook: bar(0.06, 0.012, 0.02) attached to handle at back, side right, angle right_angle;
    }
    state seen { hook_r_handle: (0.0, 0.4, 0.02, 0.8); hook_r_hook: (0.02, 0.788, 0.08, 0.8); }"#,
    },
];

/// The codes of PDDL import, plan files and plan validation (sorted by
/// code). `E0808`–`E0810` are reported by `faber_plan`'s validator; their
/// examples are run there (`runtime/plan/tests/codes.rs`).
pub const PDDL: &[CodeInfo] = &[
    CodeInfo {
        code: "E0801",
        title: "unbalanced parentheses in a PDDL file",
        explanation: r#"A PDDL file is a sequence of s-expressions; every `(` needs its `)`.
The error points at the `(` that was left open, or at a `)` that closes
nothing.

Erroneous example:

    (define (domain bw)
      (:predicates (clear ?x))

The `(define` list is never closed.

Corrected example:

    (define (domain bw)
      (:predicates (clear ?x)))

An editor that matches parentheses helps; `;` starts a comment to the
end of the line, so a parenthesis after `;` does not count."#,
    },
    CodeInfo {
        code: "E0802",
        title: "PDDL construct outside the fragment faber reads",
        explanation: r#"faber reads STRIPS PDDL with `:typing`, `:negative-preconditions` and
`:equality`, plus domain constants, ADL conditions (`or`, `imply`,
`exists`, `forall`) in preconditions, goals and `(:derived …)` rules, and
`:derived-predicates`, and conditional and universal effects (`when`,
`forall` in an `:effect`). Union types (`either`), numeric fluents
(`:functions`, `increase`), durative actions, and a connective or
quantifier where only an atom may be (`(not (exists …))` as an effect) are
reported here rather than dropped, because dropping them would change
which plans are valid.

Erroneous example:

    (define (domain transport) (:requirements :strips :typing)
      (:types truck plane location)
      (:predicates (at ?x - (either truck plane) ?l - location)))

Corrected example:

    (define (domain transport) (:requirements :strips :typing)
      (:types truck plane - vehicle vehicle location)
      (:predicates (at ?x - vehicle ?l - location)))

Introduce a common supertype, as here, or compile the construct away
with a PDDL normaliser before importing."#,
    },
    CodeInfo {
        code: "E0803",
        title: "unknown name in a PDDL file",
        explanation: r#"A predicate, type, object, constant or variable is used but never
declared. A predicate must appear in `(:predicates …)`, a type in
`(:types …)`, a variable among the action's parameters, a constant used
in an action in the domain's `(:constants …)`, and an object used in
`:init` or `:goal` in the problem's `(:objects …)` or the domain's
constants.

Erroneous example:

    (define (domain bw) (:predicates (clear ?x) (holding ?x))
      (:action pick :parameters (?x)
        :precondition (clear ?y) :effect (holding ?x)))

`?y` is not a parameter of `pick`.

Corrected example:

    (define (domain bw) (:predicates (clear ?x) (holding ?x))
      (:action pick :parameters (?x)
        :precondition (clear ?x) :effect (holding ?x)))

Declare the name, or correct its spelling (PDDL names are
case-insensitive)."#,
    },
    CodeInfo {
        code: "E0804",
        title: "wrong number of arguments in a PDDL atom",
        explanation: r#"An atom has a different number of arguments than its predicate was
declared with in `(:predicates …)`. Equality `(= a b)` always takes two.

Erroneous example:

    (define (domain bw) (:predicates (on ?x ?y) (clear ?x))
      (:action unstack :parameters (?x ?y)
        :precondition (on ?x) :effect (clear ?y)))

Corrected example:

    (define (domain bw) (:predicates (on ?x ?y) (clear ?x))
      (:action unstack :parameters (?x ?y)
        :precondition (on ?x ?y) :effect (clear ?y)))

Give the atom as many arguments as its declaration has, or correct the
declaration."#,
    },
    CodeInfo {
        code: "E0805",
        title: "duplicate PDDL name, or two names that become one faber name",
        explanation: r#"Each type, constant, object, predicate, action and parameter name must
be declared once. faber names are lowercase atoms in which `-` becomes
`_`, so `truck-1` and `truck_1` would be the same faber name and cannot
both be declared.

Erroneous example:

    (define (domain d) (:predicates (ready ?x)))
    (define (problem p) (:domain d) (:objects truck-1 truck_1)
      (:init (ready truck-1)) (:goal (ready truck_1)))

Corrected example:

    (define (domain d) (:predicates (ready ?x)))
    (define (problem p) (:domain d) (:objects truck-1 truck-2)
      (:init (ready truck-1)) (:goal (ready truck-2)))

Rename one of the two in the PDDL file."#,
    },
    CodeInfo {
        code: "E0806",
        title: "malformed PDDL",
        explanation: r#"The file is balanced but not shaped like a PDDL domain or problem: a
section faber does not know, a missing name, a `-` with no type after
it, a variable where a name was expected, or a problem without a goal.
The shapes are `(define (domain NAME) (:requirements …) (:types …)
(:constants …) (:predicates …) (:action …)*)` and `(define (problem
NAME) (:domain NAME) (:objects …) (:init …) (:goal …))`.

Erroneous example:

    (define (domain bw) (:predicates (clear ?x)))
    (define (problem p) (:domain bw)
      (:objects a b) (:init (clear a)))

The problem has no `(:goal …)`.

Corrected example:

    (define (domain bw) (:predicates (clear ?x)))
    (define (problem p) (:domain bw)
      (:objects a b) (:init (clear a)) (:goal (clear a)))"#,
    },
    CodeInfo {
        code: "E0807",
        title: "malformed plan file",
        explanation: r#"A plan file holds one ground action per line in PDDL plan format, as
Fast Downward, pyperplan and VAL write them: `(pick-up a)`, optionally
numbered (`0: (pick-up a)`, `1.000: (pick-up a) [1.000]`); `;` starts a
comment.

Erroneous example:

    (pick-up a
    (stack a b)

The first step is never closed.

Corrected example:

    (pick-up a)
    (stack a b)
    ; cost = 2 (unit cost)

Write each step as one parenthesised action with its objects."#,
    },
    CodeInfo {
        code: "E0808",
        title: "plan step names an unknown action or object",
        explanation: r#"A step of the plan being validated does not name an action schema of
the domain, gives it the wrong number of arguments, or names an object
that does not exist or does not have the parameter's sort. Names are
compared case-insensitively, with `-` read as `_`.

Erroneous example (a domain, a problem, and the plan):

    (define (domain d) (:predicates (at ?x))
      (:action go :parameters (?x) :precondition (and) :effect (at ?x)))
    (define (problem p) (:domain d) (:objects home work)
      (:init) (:goal (at work)))
    (go home work)

`go` takes one argument.

Corrected example:

    (define (domain d) (:predicates (at ?x))
      (:action go :parameters (?x) :precondition (and) :effect (at ?x)))
    (define (problem p) (:domain d) (:objects home work)
      (:init) (:goal (at work)))
    (go work)

Check that the plan was made for this domain and problem."#,
    },
    CodeInfo {
        code: "E0809",
        title: "plan step is not applicable",
        explanation: r#"Validation replays the plan from the initial state. This step's action
has a precondition that does not hold in the state reached by the steps
before it; the message names the first such precondition, ground.

Erroneous example (a domain, a problem, and the plan):

    (define (domain d) (:predicates (door ?x) (in ?x))
      (:action enter :parameters (?x) :precondition (door ?x) :effect (in ?x)))
    (define (problem p) (:domain d) (:objects hall attic)
      (:init (door hall)) (:goal (in hall)))
    (enter attic)

`attic` has no door: `door(attic)` does not hold.

Corrected example:

    (define (domain d) (:predicates (door ?x) (in ?x))
      (:action enter :parameters (?x) :precondition (door ?x) :effect (in ?x)))
    (define (problem p) (:domain d) (:objects hall attic)
      (:init (door hall)) (:goal (in hall)))
    (enter hall)

The plan is wrong for this problem (or was made for a different initial
state). Re-plan with `faber plan`, or insert the missing steps."#,
    },
    CodeInfo {
        code: "E0810",
        title: "plan does not reach the goal",
        explanation: r#"Every step of the plan applied, but in the final state some goal
literal is false; the message names the first one.

Erroneous example (a domain, a problem, and the plan):

    (define (domain d) (:predicates (lit ?x))
      (:action light :parameters (?x) :precondition (and)
        :effect (lit ?x)))
    (define (problem p) (:domain d) (:objects a b)
      (:init) (:goal (and (lit a) (lit b))))
    (light a)

Corrected example:

    (define (domain d) (:predicates (lit ?x))
      (:action light :parameters (?x) :precondition (and)
        :effect (lit ?x)))
    (define (problem p) (:domain d) (:objects a b)
      (:init) (:goal (and (lit a) (lit b))))
    (light a)
    (light b)

Complete the plan, or check that it was made for this problem's goal."#,
    },
    CodeInfo {
        code: "E0811",
        title: "derived predicate in an effect or in `:init`",
        explanation: r#"A derived predicate holds exactly where its `(:derived …)` rules say,
in every state: an action cannot add or delete it, and a problem cannot
list it in `:init`. (PDDL forbids both; the planner evaluates the rules
after every step.)

Erroneous example:

    (define (domain d) (:requirements :strips :derived-predicates)
      (:predicates (lit ?x) (seen ?x))
      (:derived (seen ?x) (lit ?x))
      (:action look :parameters (?x) :precondition (and) :effect (seen ?x)))

Corrected example:

    (define (domain d) (:requirements :strips :derived-predicates)
      (:predicates (lit ?x) (seen ?x))
      (:derived (seen ?x) (lit ?x))
      (:action look :parameters (?x) :precondition (and) :effect (lit ?x)))

Change what the rules read instead (here `lit`), or make the predicate a
fluent by removing its rules."#,
    },
    CodeInfo {
        code: "E0812",
        title: "conditional effect cannot be imported into faber",
        explanation: r#"A faber action's `add:` and `del:` lists are atoms over its parameters,
made true or false whatever the state. A conditional effect (`when`) or
a universal one (`forall` in an effect) depends on the state or ranges
over objects, which no faber action can say: `faber pddl import` refuses
the domain (nothing is written) and reports each such effect.

Erroneous example:

    (define (domain d) (:requirements :strips :conditional-effects)
      (:predicates (on ?x) (lit ?x))
      (:action light :parameters (?x) :precondition (and)
        :effect (when (on ?x) (lit ?x))))

Corrected example (the condition made a precondition):

    (define (domain d) (:requirements :strips)
      (:predicates (on ?x) (lit ?x))
      (:action light :parameters (?x) :precondition (on ?x)
        :effect (lit ?x)))

The PDDL files themselves are planned and validated with their
conditional effects: `faber plan DOMAIN.pddl PROBLEM.pddl`, `faber
validate DOMAIN.pddl PROBLEM.pddl PLAN`."#,
    },
    CodeInfo {
        code: "W0801",
        title: "PDDL requirement not implemented",
        explanation: r#"The domain declares a requirement (for example `:fluents` or
`:action-costs`) that faber does not implement. The domain is still
read: many domains declare more than they use. A construct that
actually needs the requirement is an `E0802` error where it occurs.

Erroneous example:

    (define (domain bw) (:requirements :strips :fluents)
      (:predicates (clear ?x)))

Corrected example:

    (define (domain bw) (:requirements :strips)
      (:predicates (clear ?x)))

Nothing needs fixing if the domain uses only STRIPS; removing the
requirement silences the warning."#,
    },
    CodeInfo {
        code: "W0802",
        title: "problem names a different domain",
        explanation: r#"The problem's `(:domain NAME)` differs from the name of the domain file
it was read with, for example `(:domain logistics)` read with
`(define (domain logistics-strips) …)`. The problem is still read
against the given domain.

Erroneous example:

    (define (domain bw) (:predicates (clear ?x)))
    (define (problem p) (:domain blocks)
      (:objects a) (:init (clear a)) (:goal (clear a)))

Corrected example:

    (define (domain bw) (:predicates (clear ?x)))
    (define (problem p) (:domain bw)
      (:objects a) (:init (clear a)) (:goal (clear a)))

Pass the right domain file, or correct the name."#,
    },
    CodeInfo {
        code: "W0803",
        title: "`:metric` is ignored",
        explanation: r#"faber's planner minimises the number of actions (unit costs). A
problem's `(:metric …)` is read and ignored: the plan found is shortest
in steps, not in cost.

Erroneous example:

    (define (domain bw) (:predicates (clear ?x)))
    (define (problem p) (:domain bw) (:objects a)
      (:init (clear a)) (:goal (clear a))
      (:metric minimize (total-cost)))

Corrected example:

    (define (domain bw) (:predicates (clear ?x)))
    (define (problem p) (:domain bw) (:objects a)
      (:init (clear a)) (:goal (clear a)))

Nothing needs fixing for STRIPS problems; for cost-sensitive planning
use a planner that supports action costs."#,
    },
];

/// The example blocks of an explanation: runs of lines indented four
/// spaces (blank lines inside a run belong to it), indentation removed.
/// The first is the erroneous example, the second the corrected one.
pub fn examples(explanation: &str) -> Vec<String> {
    let mut blocks = vec![];
    let mut cur: Option<String> = None;
    let mut blanks = 0;
    for line in explanation.lines() {
        if let Some(code) = line.strip_prefix("    ") {
            let b = cur.get_or_insert_with(String::new);
            for _ in 0..blanks {
                b.push('\n');
            }
            blanks = 0;
            b.push_str(code);
            b.push('\n');
        } else if line.trim().is_empty() && cur.is_some() {
            blanks += 1;
        } else if let Some(b) = cur.take() {
            blocks.push(b);
            blanks = 0;
        }
    }
    blocks.extend(cur);
    blocks
}

/// What breaks the registry format in `table`, one line per problem (empty
/// when none): codes sorted, unique and in the registry's range
/// (`in_range`); titles one lowercase line with no final period (a first
/// word in capitals, an acronym such as `PDDL`, is fine); explanations of
/// 8 to 25 lines without trailing whitespace, with an erroneous and a
/// corrected example ([`examples`]).
pub fn format_problems(table: &[CodeInfo], in_range: impl Fn(&str) -> bool) -> Vec<String> {
    let mut out = vec![];
    for w in table.windows(2) {
        if w[0].code >= w[1].code {
            out.push(format!("{} must come after {}", w[0].code, w[1].code));
        }
    }
    for c in table {
        let code = c.code;
        let first = c.title.split(' ').next().unwrap_or_default();
        let lines = c.explanation.lines().count();
        let problems = [
            (!in_range(code), "not in the registry's range".to_string()),
            (c.title.is_empty(), "no title".into()),
            (
                c.title.ends_with('.'),
                "the title ends with a period".into(),
            ),
            (
                first.starts_with(char::is_uppercase) && first.chars().any(char::is_lowercase),
                "the title must start in lowercase".into(),
            ),
            (
                !(8..=25).contains(&lines),
                format!("{lines} lines, expected 8 to 25"),
            ),
            (
                c.explanation.lines().any(|l| l.trim_end() != l),
                "trailing whitespace".into(),
            ),
            (
                examples(c.explanation).len() < 2,
                "needs an erroneous and a corrected example".into(),
            ),
        ];
        out.extend(
            problems
                .into_iter()
                .filter(|(bad, _)| *bad)
                .map(|(_, why)| format!("{code}: {why}")),
        );
    }
    out
}

/// The parts of a PDDL example block: the domain (from `(define (domain`),
/// the problem (from `(define (problem`), and every other line as a plan
/// file. Parts are split at the lines where the parenthesis depth returns
/// to zero (`;` comments ignored), so an unbalanced text stays one part.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PddlExample {
    /// The domain's text.
    pub domain: Option<String>,
    /// The problem's text.
    pub problem: Option<String>,
    /// The remaining lines: a plan file.
    pub plan: Option<String>,
}

/// Splits a PDDL example block into its [`PddlExample`] parts.
pub fn pddl_example(block: &str) -> PddlExample {
    let mut parts = PddlExample::default();
    let mut form = String::new();
    let mut depth = 0i64;
    for line in block.lines() {
        form.push_str(line);
        form.push('\n');
        let code = line.split(';').next().unwrap_or_default();
        depth += code.matches('(').count() as i64 - code.matches(')').count() as i64;
        if depth <= 0 {
            file_part(&mut parts, std::mem::take(&mut form));
            depth = 0;
        }
    }
    if !form.trim().is_empty() {
        file_part(&mut parts, form);
    }
    parts
}

fn file_part(parts: &mut PddlExample, form: String) {
    let head: String = form.split_whitespace().take(2).collect();
    let slot = match head.as_str() {
        "(define(domain" => &mut parts.domain,
        "(define(problem" => &mut parts.problem,
        _ => &mut parts.plan,
    };
    slot.get_or_insert_with(String::new).push_str(&form);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::resolve::Loader;
    use crate::span::{FileId, SourceMap};

    /// A code of the language's ranges: `E0000`–`E0799` or `W0000`–`W0799`.
    fn in_language_range(s: &str) -> bool {
        let b = s.as_bytes();
        b.len() == 5
            && (b[0] == b'E' || b[0] == b'W')
            && b[1..].iter().all(u8::is_ascii_digit)
            && b[1] == b'0'
            && b[2] <= b'7'
    }

    #[test]
    fn the_language_registry_keeps_the_format() {
        let wrong = format_problems(LANGUAGE, in_language_range);
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }

    #[test]
    fn the_pddl_registry_keeps_the_format() {
        let wrong = format_problems(PDDL, |c| c.len() == 5 && c[1..].starts_with("08"));
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }

    #[test]
    fn the_format_check_finds_what_is_wrong() {
        let bad = CodeInfo {
            code: "E0900",
            title: "Ends with a period.",
            explanation: "one line  ",
        };
        let got = format_problems(&[bad, bad], |_| false).join("\n");
        for why in [
            "E0900 must come after E0900",
            "not in the registry's range",
            "ends with a period",
            "start in lowercase",
            "1 lines",
            "trailing whitespace",
            "needs an erroneous",
        ] {
            assert!(got.contains(why), "`{why}` not in:\n{got}");
        }
    }

    #[test]
    fn pddl_examples_are_split_into_domain_problem_and_plan() {
        let got = pddl_example(
            "(define (domain d)\n  (:predicates))\n(define (problem p)) ; x)\n(go a)\n(go b\n",
        );
        assert_eq!(
            got.domain.as_deref(),
            Some("(define (domain d)\n  (:predicates))\n")
        );
        assert_eq!(got.problem.as_deref(), Some("(define (problem p)) ; x)\n"));
        assert_eq!(got.plan.as_deref(), Some("(go a)\n(go b\n"));
        let open = pddl_example("(define (domain d)\n  (:predicates)\n");
        assert_eq!(
            open.domain.as_deref(),
            Some("(define (domain d)\n  (:predicates)\n")
        );
    }

    /// The used file of the E0104 examples: a scene to import.
    const DESK: &str = "module desk;\nobject box: object;\nscene desk { box at (0.0, 0.0, 0.05) size (0.1, 0.1, 0.1); }\n";

    /// Serves the files the E0102 and E0104 examples name.
    struct ExampleFiles;

    impl Loader for ExampleFiles {
        fn load(&mut self, _from: &str, path: &str) -> Result<(String, String), String> {
            match path {
                "lib/shapes.fab" => Ok((path.to_string(), "module shapes;\n".to_string())),
                "lib/desk.fab" => Ok((path.to_string(), DESK.to_string())),
                _ => Err(format!("{path}: no such file")),
            }
        }
    }

    /// The codes reported for an example (E0005's are Prolog files).
    fn reported(code: &str, text: &str) -> Vec<&'static str> {
        let mut sources = SourceMap::new();
        if code == "E0005" {
            let file = sources.add("example.pl", text);
            let mut symbols = crate::ir::Interner::default();
            let (_, diags) = crate::prolog::parse_program(&sources, file, &mut symbols);
            return diags.iter().map(|d| d.code).collect();
        }
        // E0009's example needs brackets past the limit: `[…]` stands for them.
        let deep = |n: u32| format!("{}a{}", "[".repeat(n as usize), "]".repeat(n as usize));
        let text = text.replace("[…]", &deep(crate::syntax::MAX_NESTING + 1));
        // E0010's example needs more errors than the cap: `…` stands for them.
        let text = if code == "E0010" {
            text.replace("…\n", &"sort 1;\n".repeat(crate::MAX_ERRORS_PER_FILE))
        } else {
            text
        };
        let root = sources.add("example.fab", text);
        let crate::Reported {
            value: _,
            diagnostics: diags,
        } = crate::compile(&mut sources, root, &mut ExampleFiles);
        diags.iter().map(|d| d.code).collect()
    }

    /// Each example is run through `reported`: the first example of each
    /// explanation must report its code, the second (the corrected one)
    /// nothing at all. Codes in `elsewhere` are reported by another crate,
    /// which runs their examples; here both must be clean.
    fn run_examples(
        table: &[CodeInfo],
        elsewhere: &[&str],
        reported: impl Fn(&str, &str) -> Vec<&'static str>,
    ) -> Vec<String> {
        let mut wrong = vec![];
        for c in table {
            let blocks = examples(c.explanation);
            let [bad, good, ..] = blocks.as_slice() else {
                wrong.push(format!(
                    "{}: needs an erroneous and a corrected example",
                    c.code
                ));
                continue;
            };
            let got = reported(c.code, bad);
            if elsewhere.contains(&c.code) {
                if !got.is_empty() {
                    wrong.push(format!(
                        "{}: the erroneous example reads as {got:?}",
                        c.code
                    ));
                }
            } else if !got.contains(&c.code) {
                wrong.push(format!("{}: the erroneous example reports {got:?}", c.code));
            }
            let got = reported(c.code, good);
            if !got.is_empty() {
                wrong.push(format!("{}: the corrected example reports {got:?}", c.code));
            }
        }
        wrong
    }

    /// The first example of each explanation reports its code; the second
    /// (the corrected one) reports nothing at all.
    #[test]
    fn examples_report_their_code_and_fixes_are_clean() {
        // E0006 (a file that is not UTF-8) is the driver's, which reads files.
        let wrong = run_examples(LANGUAGE, &["E0006"], reported);
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }

    /// The codes the PDDL reader and the plan reader report for an example.
    fn pddl_reported(_code: &str, block: &str) -> Vec<&'static str> {
        let parts = pddl_example(block);
        let codes = |ds: &[crate::Diagnostic]| ds.iter().map(|d| d.code).collect::<Vec<_>>();
        let mut out = vec![];
        if let Some(text) = &parts.domain {
            match crate::pddl::read::read_domain(FileId(0), text).into_result() {
                Ok((domain, warnings)) => {
                    out.extend(codes(&warnings));
                    if let Some(p) = &parts.problem {
                        match crate::pddl::read::read_problem(FileId(1), p, &domain).into_result() {
                            Ok((_, warnings)) => out.extend(codes(&warnings)),
                            Err(errors) => out.extend(codes(&errors)),
                        }
                    }
                }
                Err(errors) => out.extend(codes(&errors)),
            }
        }
        if let Some(plan) = &parts.plan
            && let Err(errors) = crate::pddl::plan::read_plan(FileId(2), plan).into_result()
        {
            out.extend(codes(&errors));
        }
        out
    }

    /// Every PDDL example goes through the readers; the validator's codes
    /// (`E0808`–`E0810`) are checked in `faber_plan`'s tests, and here
    /// their examples must read cleanly.
    #[test]
    fn pddl_examples_report_their_code_and_fixes_are_clean() {
        // E0812 is `faber pddl import`'s, whose tests run its examples.
        let wrong = run_examples(PDDL, &["E0808", "E0809", "E0810", "E0812"], pddl_reported);
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }
}
