% differential test: existence
known(a).

%? known(X)
%? unknown_thing(X)
%? call(unknown_thing)
%? known(X), nope(X)
