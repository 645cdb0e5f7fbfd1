% differential test: strings format

%? format("~w and ~a~n", [foo, bar])
%? format("~q ~p~n", ['A b', [x]])
%? format("~d ~2d~n", [42, 314])
%? format("~a~n", abc)
%? format("~4f|~e~n", [3.14159, 2.5])
%? format("~s~n", [[104, 105]])
%? write(f(x, 'A')), nl
%? print('A'), nl
%? writeq(['a b', "s"]), nl
%? write_canonical([a|'B']), nl
%? writeln(hello)
%? format("~~ ~c~n", [65])
