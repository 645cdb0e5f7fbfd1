% A Prolog file holds clauses and directives only.
sort cube <: object;
on(a, b).
%~ error[E0005] 2:1 faber declarations are not allowed in a Prolog file
