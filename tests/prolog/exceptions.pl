% differential test: exceptions
p(1). p(2).
safe_div(X, Y, Z) :- catch(Z is X / Y, error(E, _), (Z = err(E))).

%? catch(throw(my), X, true)
%? catch(throw(f(1)), f(X), true)
%? catch(p(X), _, true)
%? safe_div(1, 0, Z)
%? safe_div(6, 3, Z)
%? catch(undefined_pred_xyz, error(E, _), true)
%? catch(atom_length(X, Y), error(E, _), true)
%? throw(oops)
%? catch((p(X), X > 1, throw(found(X))), found(Y), true)
