% A Prolog file may hold directives: one whose goal does not read is a
% syntax error, not the faber error for directives (E0307).
:- dynamic foo/1.
foo(1).
%~ error[E0001] 3:12 expected
