// The reward language (.rv): one program per file.
//
//   reward drive for driving(speed: float, collision: bool) {
//       let speed_temp = 0.5
//       component speed_reward = sigmoid(-abs(speed - 9.75) / speed_temp)
//       total = if collision then -1.0 else speed_reward
//   }
//
// Newlines are not significant: every statement starts with a keyword, so an
// expression ends where the next statement begins. Precedence is encoded by
// one rule per level (lowest first), each a flat list, so that the parse tree
// of a long chain `a + b + ... + z` is shallow; the AST builder folds the
// lists left to right. Rules marked "error production" accept constructs that
// code-writing models often produce (Python assignment, `return`, `x if c
// else y`, `&&`); the AST builder turns them into targeted diagnostics.
grammar Reward;

// ---------------------------------------------------------------- parser

program       : REWARD name=IDENT FOR env=IDENT LPAREN paramList? RPAREN block EOF ;
paramList     : param (COMMA param)* COMMA? ;
param         : IDENT COLON typeName ;
typeName      : dotted (LBRACKET (length=typeLength (COMMA cols=typeLength)?)? RBRACKET)? ;  // checked later: float[N], float[N, M]
typeLength    : INT | NUMBER | IDENT ;

block         : LBRACE statement* RBRACE ;
statement     : (letStmt | componentStmt | totalStmt | ifStmt | assignStmt | accumulateStmt | reservedStmt
                 | returnStmt) SEMI? ;
letStmt       : LET IDENT ASSIGN expr ;
componentStmt : COMPONENT IDENT ASSIGN expr ;
totalStmt     : TOTAL ASSIGN expr ;
ifStmt        : IF expr block elifClause* elseClause? ;
elifClause    : (ELIF | ELSE IF) expr block ;
elseClause    : ELSE block ;
assignStmt    : IDENT (LBRACKET element=expr RBRACKET)? ASSIGN value=expr ;  // `success = c`; else an error production
accumulateStmt: (IDENT | TOTAL | REWARD) op=(PLUS_ASSIGN | MINUS_ASSIGN | STAR_ASSIGN | SLASH_ASSIGN) expr ;  // error production
reservedStmt  : LET word=(REWARD | TOTAL | COMPONENT) ASSIGN expr  // error production: a keyword as a name
              | word=REWARD ASSIGN expr
              ;
returnStmt    : RETURN (returnItem (COMMA returnItem)*)? ;  // error production
returnItem    : expr | dictLiteral | word=(REWARD | TOTAL) ;
dictLiteral   : LBRACE (dictEntry (COMMA dictEntry)* COMMA?)? RBRACE ;
dictEntry     : key=(STRING | IDENT) COLON expr ;

expr          : IF expr THEN expr (ELIF expr THEN expr)* ELSE expr   # ifExpr
              | orExpr (IF orExpr ELSE expr)?                        # plainExpr
              ;                                           // the `x if c else y` suffix is an error production
orExpr        : andExpr ((OR | C_OR) andExpr)* ;
andExpr       : notExpr ((AND | C_AND) notExpr)* ;
notExpr       : (NOT | C_NOT) notExpr
              | comparison
              ;
comparison    : additive (compareOp additive)* ;
compareOp     : LT | LE | GT | GE | EQ | NE ;
additive      : multiplicative ((PLUS | MINUS) multiplicative)* ;
multiplicative: unary ((STAR | SLASH | DSLASH | PERCENT) unary)* ;
unary         : (MINUS | PLUS) unary
              | power
              ;
power         : postfix ((POW | CARET) unary)? ;
postfix       : primary (LBRACKET subscript (COMMA subscript)* RBRACKET)* ;  // two for a matrix; checked later
subscript     : expr                                      # indexSubscript
              | lo=expr? COLON hi=expr? (COLON step=expr?)?  # sliceSubscript
              | ELLIPSIS                                  # ellipsisSubscript  // error production
              ;
primary       : INT                                       # intLiteral
              | NUMBER                                    # floatLiteral
              | BAD_NUMBER                                # badNumber
              | (TRUE | FALSE)                            # boolLiteral
              | STRING                                    # stringLiteral  // error production
              | dotted (LPAREN argList? RPAREN)?          # nameOrCall
              | LPAREN expr RPAREN                        # parenExpr
              | LBRACKET argList? RBRACKET                # vectorLiteral
              ;
dotted        : IDENT (DOT IDENT)* ;
argList       : argument (COMMA argument)* COMMA? ;
argument      : (keyword=IDENT ASSIGN)? expr ;             // only `axis=` is valid; the others are error productions

// ---------------------------------------------------------------- lexer

REWARD    : 'reward' ;
FOR       : 'for' ;
LET       : 'let' ;
COMPONENT : 'component' ;
TOTAL     : 'total' ;
IF        : 'if' ;
THEN      : 'then' ;
ELIF      : 'elif' ;
ELSE      : 'else' ;
AND       : 'and' ;
OR        : 'or' ;
NOT       : 'not' ;
TRUE      : 'true' | 'True' ;
FALSE     : 'false' | 'False' ;
RETURN    : 'return' ;

INT        : DIGITS ;
NUMBER     : DIGITS '.' DIGITS? EXPONENT?
           | DIGITS EXPONENT
           | '.' DIGITS EXPONENT?
           ;
// Number-like text that is not a number: `1e`, `1.5e+`, `2x`, `1.2.3`, `0x1f`.
BAD_NUMBER : (DIGITS ('.' DIGITS?)? | '.' DIGITS) [eE] [+-]?
           | (DIGITS ('.' DIGITS?)? | '.' DIGITS) EXPONENT? [a-zA-Z_] [a-zA-Z_0-9]*
           | DIGITS '.' DIGITS? '.' [0-9.]*
           ;
IDENT      : [a-zA-Z_] [a-zA-Z_0-9]* ;
// Not a value of the language; lexed so that `"x"` is one clear error.
STRING     : '"' ~["\r\n]* '"' | '\'' ~['\r\n]* '\'' ;

POW      : '**' ;
PLUS_ASSIGN  : '+=' ;
MINUS_ASSIGN : '-=' ;
STAR_ASSIGN  : '*=' ;
SLASH_ASSIGN : '/=' ;
ELLIPSIS     : '...' ;
DSLASH   : '//' ;
LE       : '<=' ;
GE       : '>=' ;
EQ       : '==' ;
NE       : '!=' ;
C_AND    : '&&' ;
C_OR     : '||' ;
C_NOT    : '!' ;
CARET    : '^' ;
LT       : '<' ;
GT       : '>' ;
ASSIGN   : '=' ;
PLUS     : '+' ;
MINUS    : '-' ;
STAR     : '*' ;
SLASH    : '/' ;
PERCENT  : '%' ;
LPAREN   : '(' ;
RPAREN   : ')' ;
LBRACKET : '[' ;
RBRACKET : ']' ;
LBRACE   : '{' ;
RBRACE   : '}' ;
COMMA    : ',' ;
COLON    : ':' ;
SEMI     : ';' ;
DOT      : '.' ;

COMMENT  : '#' ~[\r\n]* -> channel(HIDDEN) ;
WS       : [ \t\r\n\f]+ -> skip ;

fragment DIGITS   : [0-9]+ ;
fragment EXPONENT : [eE] [+-]? DIGITS ;
